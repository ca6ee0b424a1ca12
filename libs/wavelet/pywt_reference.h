// Test helper: one-level pywt.dwt2 references computed by PyWavelets itself
// (Debian python3-pywt, run with /usr/bin/python3) on data written by the test.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace lm::wavelet::test {

inline const char* kPython = "/usr/bin/python3";

/// Empty when PyWavelets can be used, else why not (for GTEST_SKIP).
inline std::string pywt_unavailable() {
  if (!std::filesystem::exists(kPython)) return std::string(kPython) + " is missing";
  const std::string probe = std::string(kPython) + " -c 'import pywt, numpy' >/dev/null 2>&1";
  if (std::system(probe.c_str()) != 0) return "PyWavelets (python3-pywt) is not installed";
  return {};
}

template <class T>
struct PywtInput {
  std::vector<T> values;  ///< row-major, height × width
  int width = 0, height = 0;
};

/// pywt.dwt2 of each input (float32 when T is float, so pywt computes in float
/// too) for each (wavelet, mode) pair: result[input][case] = cA, cH, cV, cD
/// concatenated, in float64. One Python run for everything (its start-up is
/// the slow part). Throws std::runtime_error when the run fails.
template <class T>
std::vector<std::vector<std::vector<double>>> pywt_dwt2(const std::vector<PywtInput<T>>& inputs,
                                                        const std::vector<std::pair<std::string, std::string>>& cases) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("lm-wavelet-pywt-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string script_path = (dir / "ref.py").string();
  {
    std::ofstream script(script_path);
    script << "import sys, numpy as np, pywt\n"
              "split = sys.argv.index('--')\n"
              "for spec in sys.argv[2:split]:\n"
              "    path, h, w = spec.rsplit(':', 2)\n"
              "    x = np.fromfile(path, dtype=sys.argv[1]).reshape(int(h), int(w))\n"
              "    for k, case in enumerate(sys.argv[split + 1:]):\n"
              "        name, mode = case.split(':')\n"
              "        cA, (cH, cV, cD) = pywt.dwt2(x, name, mode=mode)\n"
              "        with open(path + '.' + str(k), 'wb') as out:\n"
              "            for c in (cA, cH, cV, cD):\n"
              "                np.asarray(c, dtype=np.float64).tofile(out)\n";
  }
  std::string command = std::string(kPython) + " " + script_path + (sizeof(T) == 4 ? " float32" : " float64");
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const std::string path = (dir / ("in" + std::to_string(i))).string();
    std::ofstream in(path, std::ios::binary);
    in.write(reinterpret_cast<const char*>(inputs[i].values.data()),
             std::streamsize(inputs[i].values.size() * sizeof(T)));
    command += " " + path + ":" + std::to_string(inputs[i].height) + ":" + std::to_string(inputs[i].width);
  }
  command += " --";
  for (const auto& [wavelet, mode] : cases) command += " " + wavelet + ":" + mode;
  if (std::system(command.c_str()) != 0) throw std::runtime_error("pywt reference failed: " + command);
  std::vector<std::vector<std::vector<double>>> results(inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i)
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const std::string path = (dir / ("in" + std::to_string(i) + "." + std::to_string(k))).string();
      std::vector<double> values(std::filesystem::file_size(path) / sizeof(double));
      std::ifstream out(path, std::ios::binary);
      out.read(reinterpret_cast<char*>(values.data()), std::streamsize(values.size() * sizeof(double)));
      results[i].push_back(std::move(values));
    }
  std::filesystem::remove_all(dir);
  return results;
}

}  // namespace lm::wavelet::test
