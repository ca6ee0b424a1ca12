#include "exr/exr_io.h"

#include <Imath/half.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImfThreading.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <exception>

#include "core/atomic_write.h"
#include "core/error.h"

namespace lm::exr {
namespace {

constexpr const char* kAttributePrefix = "lm:";

// OpenEXR reads from an Imf::IStream; this one serves bytes already in memory,
// so that standard input (which cannot seek) reads like a file.
class MemoryStream : public Imf::IStream {
 public:
  MemoryStream(const std::string& name, std::string bytes) : Imf::IStream(name.c_str()), bytes_(std::move(bytes)) {}
  bool read(char c[], int n) override {
    // A corrupt offset table can seek anywhere, so position_ + n may wrap.
    if (n < 0 || position_ > bytes_.size() || std::uint64_t(n) > bytes_.size() - position_)
      throw Error(fileName(), "truncated EXR file");
    std::memcpy(c, bytes_.data() + position_, std::size_t(n));
    position_ += std::uint64_t(n);
    return position_ < bytes_.size();
  }
  std::uint64_t tellg() override { return position_; }
  void seekg(std::uint64_t position) override { position_ = position; }

 private:
  std::string bytes_;
  std::uint64_t position_ = 0;
};

// OpenEXR 3.1 trusts the sizes a header declares: a corrupt attribute size
// or data window makes it allocate gigabytes before it notices the file is
// short. This walks the header(s) first and checks every size against the
// bytes actually there, and the data window against kMaxDimension.
class HeaderScan {
 public:
  HeaderScan(const std::string& name, const std::string& bytes) : name_(name), bytes_(bytes) {}

  void check() {
    if (bytes_.size() < 8) throw Error(name_, "truncated EXR header");
    std::int32_t version;
    std::memcpy(&version, bytes_.data() + 4, 4);
    const bool multipart = (version & 0x1000) != 0;
    position_ = 8;  // past the magic number and the version field
    do {
      check_one_header();
    } while (multipart && peek() != 0);
  }

 private:
  char peek() const {
    if (position_ >= bytes_.size()) throw Error(name_, "truncated EXR header");
    return bytes_[position_];
  }
  std::string read_string() {
    const std::size_t end = bytes_.find('\0', position_);
    if (end == std::string::npos || end - position_ > 255) throw Error(name_, "corrupt EXR header");
    std::string text = bytes_.substr(position_, end - position_);
    position_ = end + 1;
    return text;
  }
  void check_one_header() {
    while (peek() != 0) {
      const std::string attribute = read_string();
      const std::string type = read_string();
      if (position_ + 4 > bytes_.size()) throw Error(name_, "truncated EXR header");
      std::int32_t size;
      std::memcpy(&size, bytes_.data() + position_, 4);
      position_ += 4;
      if (size < 0 || std::size_t(size) > bytes_.size() - position_)
        throw Error(name_, "corrupt EXR header: attribute " + attribute + " is larger than the file");
      if (attribute == "dataWindow" && type == "box2i" && size == 16) check_data_window(position_);
      position_ += std::size_t(size);
    }
    ++position_;
  }
  void check_data_window(std::size_t at) const {
    std::int32_t box[4];
    std::memcpy(box, bytes_.data() + at, 16);
    const long long width = (long long)box[2] - box[0] + 1, height = (long long)box[3] - box[1] + 1;
    if (width <= 0 || height <= 0) throw Error(name_, "EXR has an empty data window");
    if (width > kMaxDimension || height > kMaxDimension)
      throw Error(name_, "EXR is " + std::to_string(width) + "x" + std::to_string(height) + ", larger than the " +
                             std::to_string(kMaxDimension) + " texels a side the suite accepts");
  }

  const std::string& name_;
  const std::string& bytes_;
  std::size_t position_ = 0;
};

Attributes lm_attributes(const Imf::Header& header) {
  Attributes attributes;
  for (auto it = header.begin(); it != header.end(); ++it) {
    const std::string name = it.name();
    const auto* text = dynamic_cast<const Imf::StringAttribute*>(&it.attribute());
    if (text && name.rfind(kAttributePrefix, 0) == 0) attributes[name.substr(3)] = text->value();
  }
  return attributes;
}

Image read_channels(const std::string& path, Imf::InputFile& file) {
  const Imath::Box2i window = file.header().dataWindow();
  const long long width = (long long)window.max.x - window.min.x + 1;
  const long long height = (long long)window.max.y - window.min.y + 1;
  if (width <= 0 || height <= 0) throw Error(path, "EXR has an empty data window");
  if (width > kMaxDimension || height > kMaxDimension)
    throw Error(path, "EXR is " + std::to_string(width) + "x" + std::to_string(height) +
                          ", larger than the " + std::to_string(kMaxDimension) + " texels a side the suite accepts");
  Image image;
  image.width = int(width);
  image.height = int(height);
  const Imf::ChannelList& list = file.header().channels();
  for (auto it = list.begin(); it != list.end(); ++it) image.add_channel(it.name());
  if (image.channels.empty()) throw Error(path, "EXR has no channels");

  Imf::FrameBuffer frame;
  for (Channel& channel : image.channels) {
    // Slice::Make addresses the slice from the data window's origin, which need not be (0, 0).
    frame.insert(channel.name, Imf::Slice::Make(Imf::FLOAT, channel.texels.data(), window));
  }
  file.setFrameBuffer(frame);
  file.readPixels(window.min.y, window.max.y);
  return image;
}

void require_finite(const std::string& path, const Image& image) {
  for (const Channel& channel : image.channels) {
    std::size_t bad = 0;
    for (const float value : channel.texels) bad += !std::isfinite(value);
    if (bad > 0)
      throw Error(path, "channel " + channel.name + ": " + std::to_string(bad) + " texels are NaN or infinite");
  }
}

// OpenEXR converts pixel types when reading but not when writing: half
// output needs half buffers.
std::vector<std::vector<half>> to_half(const Image& image) {
  std::vector<std::vector<half>> planes;
  for (const Channel& channel : image.channels) planes.emplace_back(channel.texels.begin(), channel.texels.end());
  return planes;
}

// OpenEXR (de)compresses line blocks on its own thread pool, serially by
// default; it gets as many threads as TBB may use (the tools' --threads).
// The blocks are written in order, so the bytes do not depend on it.
void share_threads_with_openexr() {
  const int threads = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  if (Imf::globalThreadCount() != threads) Imf::setGlobalThreadCount(threads);
}

void write_exr_file(const std::string& temporary, const Image& image, const Attributes& attributes, PixelType type) {
  Imf::Header header(image.width, image.height);
  header.compression() = Imf::ZIP_COMPRESSION;
  // Level 1: half the time of OpenEXR's default level 4 for a 512² float lightmap, files ~2 % larger.
  header.zipCompressionLevel() = 1;
  for (const auto& [key, value] : attributes) header.insert(kAttributePrefix + key, Imf::StringAttribute(value));
  const std::vector<std::vector<half>> halves = type == PixelType::Half ? to_half(image) : std::vector<std::vector<half>>{};
  const Imf::PixelType pixel = type == PixelType::Half ? Imf::HALF : Imf::FLOAT;
  const std::size_t size = type == PixelType::Half ? sizeof(half) : sizeof(float);
  Imf::FrameBuffer frame;
  for (std::size_t c = 0; c < image.channels.size(); ++c) {
    const void* texels = type == PixelType::Half ? static_cast<const void*>(halves[c].data())
                                                 : static_cast<const void*>(image.channels[c].texels.data());
    header.channels().insert(image.channels[c].name, Imf::Channel(pixel));
    frame.insert(image.channels[c].name, Imf::Slice(pixel, static_cast<char*>(const_cast<void*>(texels)), size,
                                                    size * std::size_t(image.width)));
  }
  share_threads_with_openexr();
  Imf::OutputFile file(temporary.c_str(), header);
  file.setFrameBuffer(frame);
  file.writePixels(image.height);
}

}  // namespace

ExrFile read_exr(const std::string& path) {
  std::string bytes = read_file_bytes(path);
  const std::string name = path == "-" ? "<stdin>" : path;
  if (bytes.size() < 4 || std::memcmp(bytes.data(), "\x76\x2f\x31\x01", 4) != 0)
    throw Error(name, "not an OpenEXR file");
  HeaderScan(name, bytes).check();
  ExrFile result;
  try {
    MemoryStream stream(name, std::move(bytes));
    share_threads_with_openexr();
    Imf::InputFile file(stream);
    result.attributes = lm_attributes(file.header());
    result.image = read_channels(name, file);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& error) {
    throw Error(name, std::string("corrupt EXR: ") + error.what());
  }
  require_finite(name, result.image);
  return result;
}

void write_exr(const std::string& path, const Image& image, const Attributes& attributes, PixelType type) {
  if (image.width <= 0 || image.height <= 0 || image.channels.empty())
    throw Error(path, "refusing to write an empty image");
  write_atomically(path, [&](const std::string& temporary) {
    try {
      write_exr_file(temporary, image, attributes, type);
    } catch (const std::exception& error) {
      throw Error(path, std::string("cannot write EXR: ") + error.what());
    }
  });
}

void require_channels(const std::string& path, const Image& image, std::initializer_list<const char*> names) {
  std::string missing;
  for (const char* name : names)
    if (!image.has_channel(name)) missing += (missing.empty() ? "" : ", ") + std::string(name);
  if (!missing.empty()) throw Error(path, "missing channel(s) " + missing);
}

}  // namespace lm::exr
