#include "image.h"

#include "error.h"

namespace lm {

Image::Image(int w, int h, const std::vector<std::string>& names, float fill) : width(w), height(h) {
  for (const std::string& name : names) add_channel(name, fill);
}

int Image::channel_index(std::string_view name) const {
  for (std::size_t c = 0; c < channels.size(); ++c)
    if (channels[c].name == name) return int(c);
  return -1;
}

Channel& Image::channel(std::string_view name) {
  const int c = channel_index(name);
  if (c < 0) throw Error("image has no channel \"" + std::string(name) + "\"");
  return channels[std::size_t(c)];
}

const Channel& Image::channel(std::string_view name) const {
  return const_cast<Image&>(*this).channel(name);
}

Channel& Image::add_channel(const std::string& name, float fill) {
  channels.push_back({name, filled_texels(texel_count(), fill)});
  return channels.back();
}

Channel& Image::add_unwritten_channel(const std::string& name) {
  channels.push_back({name, unwritten_texels<float>(texel_count())});
  return channels.back();
}

}  // namespace lm
