#include "wavelet/filters.h"

#include <cmath>

#include "core/error.h"

namespace lm::wavelet {
namespace {

// Daubechies low-pass taps as PyWavelets 1.4 stores them (dec_lo); the
// high-pass is the quadrature mirror hi[j] = (-1)^(j+1) lo[F-1-j].
const std::vector<double> kDb2 = {-0.12940952255126037, 0.2241438680420134, 0.8365163037378079,
                                  0.48296291314453416};
const std::vector<double> kDb6 = {
    -0.0010773010853084796, 0.004777257510945511, 0.0005538422011614961, -0.03158203931748603,
    0.027522865530305727,   0.09750160558732304,  -0.12976686756726194,  -0.22626469396543983,
    0.31525035170919763,    0.7511339080210954,   0.49462389039845306,   0.11154074335010947};
const std::vector<double> kDb8 = {
    -0.00011747678412476953, 0.0006754494064505693, -0.00039174037337694705, -0.004870352993451574,
    0.008746094047405777,    0.013981027917398282,  -0.044088253930794755,   -0.017369301001807547,
    0.12874742662047847,     0.0004724845739132828, -0.2840155429615469,     -0.015829105256349306,
    0.5853546836542067,      0.6756307362972898,    0.31287159091429995,     0.05441584224310401};
const std::vector<double> kDb10 = {
    -1.3264202894521244e-05, 9.358867032006959e-05, -0.00011646685512928545, -0.0006858566949597116,
    0.001992405295185056,    0.001395351747052901,  -0.010733175483330575,   0.0036065535669561697,
    0.033212674059341,       -0.029457536821875813, -0.07139414716639708,    0.09305736460357235,
    0.12736934033579325,     -0.19594627437737705,  -0.24984642432731538,    0.2811723436605775,
    0.6884590394536035,      0.5272011889317256,    0.1881768000776915,      0.026670057900555554};
// CDF analysis pairs as PyWavelets pads them (leading zero) to a common length.
const std::vector<double> kBior22Lo = {0.0, -0.1767766952966369, 0.3535533905932738, 1.0606601717798212,
                                       0.3535533905932738, -0.1767766952966369};
const std::vector<double> kBior22Hi = {0.0, 0.3535533905932738, -0.7071067811865476, 0.3535533905932738,
                                       0.0, 0.0};
const std::vector<double> kBior44Lo = {0.0,
                                       0.03782845550726404,
                                       -0.023849465019556843,
                                       -0.11062440441843718,
                                       0.37740285561283066,
                                       0.8526986790088938,
                                       0.37740285561283066,
                                       -0.11062440441843718,
                                       -0.023849465019556843,
                                       0.03782845550726404};
const std::vector<double> kBior44Hi = {0.0,
                                       -0.06453888262869706,
                                       0.04068941760916406,
                                       0.41809227322161724,
                                       -0.7884856164055829,
                                       0.41809227322161724,
                                       0.04068941760916406,
                                       -0.06453888262869706,
                                       0.0,
                                       0.0};

std::vector<double> quadrature_mirror(const std::vector<double>& lo) {
  const std::size_t f = lo.size();
  std::vector<double> hi(f);
  for (std::size_t j = 0; j < f; ++j) hi[j] = (j % 2 ? 1.0 : -1.0) * lo[f - 1 - j];
  return hi;
}

// Where the response to a unit step, |sum_{j<k} hi[j]|, peaks: the detail
// d(t + k) then sits on the step between t and t+1. Ties (the symmetric CDF
// high-passes respond equally on both sides) keep both offsets.
std::vector<int> peak_offsets(const std::vector<double>& hi) {
  std::vector<double> response(hi.size() + 1, 0.0);
  double sum = 0.0, best = 0.0;
  for (std::size_t k = 1; k <= hi.size(); ++k) {
    sum += hi[k - 1];
    response[k] = std::abs(sum);
    best = std::max(best, response[k]);
  }
  std::vector<int> offsets;
  for (std::size_t k = 1; k <= hi.size(); ++k)
    if (response[k] > best * (1.0 - 1e-9)) offsets.push_back(int(k));
  return offsets;
}

FilterBank make_bank(std::vector<double> lo, std::vector<double> hi, bool is_lifting) {
  FilterBank bank{std::move(lo), std::move(hi), is_lifting, {}};
  bank.edge_offsets = peak_offsets(bank.hi);
  return bank;
}

}  // namespace

const FilterBank& filter_bank(Filter filter) {
  static const FilterBank banks[] = {
      make_bank({M_SQRT1_2, M_SQRT1_2}, {-M_SQRT1_2, M_SQRT1_2}, false),
      make_bank(kDb2, quadrature_mirror(kDb2), true),
      make_bank(kDb6, quadrature_mirror(kDb6), false),
      make_bank(kDb8, quadrature_mirror(kDb8), false),
      make_bank(kDb10, quadrature_mirror(kDb10), false),
      make_bank(kBior22Lo, kBior22Hi, true),
      make_bank(kBior44Lo, kBior44Hi, true),
  };
  return banks[int(filter)];
}

const std::vector<Filter>& all_filters() {
  static const std::vector<Filter> filters{Filter::Haar, Filter::D4,    Filter::D12,  Filter::D16,
                                           Filter::D20,  Filter::Cdf53, Filter::Cdf97};
  return filters;
}

std::string filter_name(Filter filter) {
  static const char* names[] = {"haar", "d4", "d12", "d16", "d20", "cdf53", "cdf97"};
  return names[int(filter)];
}

std::string pywt_name(Filter filter) {
  static const char* names[] = {"haar", "db2", "db6", "db8", "db10", "bior2.2", "bior4.4"};
  return names[int(filter)];
}

Filter parse_filter(const std::string& name) {
  for (Filter filter : all_filters())
    if (filter_name(filter) == name) return filter;
  throw Error("unknown filter \"" + name + "\" (haar, d4, d12, d16, d20, cdf53, cdf97)");
}

std::string mode_name(Mode mode) { return mode == Mode::Periodization ? "periodization" : "symmetric"; }

Mode parse_mode(const std::string& name) {
  if (name == "periodization") return Mode::Periodization;
  if (name == "symmetric") return Mode::Symmetric;
  throw Error("unknown mode \"" + name + "\" (periodization, symmetric)");
}

int band_length(int n, Filter filter, Mode mode) {
  const int f = int(filter_bank(filter).lo.size());
  return mode == Mode::Periodization ? (n + 1) / 2 : (n + f - 1) / 2;
}

}  // namespace lm::wavelet
