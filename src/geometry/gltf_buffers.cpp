#include "geometry/gltf_buffers.hpp"

// GCC 12 reports a null dereference inside nlohmann/json when its iterators' operator* is
// inlined here (a -Wnull-dereference false positive: every dereferenced iterator was compared
// with end() first). The diagnostic is located in the header, so it is turned off before it.
#pragma GCC diagnostic ignored "-Wnull-dereference"

#include <array>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace softplan::detail {
namespace {

int base64_value(unsigned char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+' || c == '-') return 62;
  if (c == '/' || c == '_') return 63;
  return -1;
}

// The payload of a base64 data: URI; nullopt when it is not one.
std::optional<std::vector<unsigned char>> decode_data_uri(const std::string& uri) {
  const std::size_t comma = uri.find(',');
  if (comma == std::string::npos || uri.rfind(";base64", comma) == std::string::npos) {
    return std::nullopt;
  }
  std::vector<unsigned char> out;
  out.reserve((uri.size() - comma) / 4 * 3);
  std::uint32_t bits = 0;
  int have = 0;
  for (std::size_t i = comma + 1; i < uri.size(); ++i) {
    const auto c = static_cast<unsigned char>(uri[i]);
    if (c == '=') break;
    const int v = base64_value(c);
    if (v < 0) return std::nullopt;
    bits = (bits << 6U) | static_cast<std::uint32_t>(v);
    have += 6;
    if (have >= 8) {
      have -= 8;
      out.push_back(static_cast<unsigned char>((bits >> static_cast<unsigned>(have)) & 0xFFU));
    }
  }
  return out;
}

}  // namespace

bool is_data_uri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

std::optional<std::string> GltfBuffers::open(std::uint64_t index, Source& source) {
  const std::string name = "buffer " + std::to_string(index);
  const nlohmann::json* buffers = doc_.contains("buffers") ? &doc_["buffers"] : nullptr;
  if (buffers == nullptr || !buffers->is_array() || index >= buffers->size()) {
    return name + " does not exist";
  }
  const nlohmann::json& buffer = (*buffers)[index];
  const auto length = buffer.find("byteLength");
  if (!buffer.is_object() || length == buffer.end() || !length->is_number_unsigned()) {
    return name + " has no byteLength";
  }
  source.declared = length->get<std::uint64_t>();
  std::uint64_t available = 0;
  const auto uri = buffer.find("uri");
  if (uri == buffer.end()) {
    if (index != 0 || !glb_bin_) return name + " has no uri and there is no GLB BIN chunk";
    source.file = path_;
    source.file_offset = glb_bin_->offset;
    available = glb_bin_->length;
  } else if (!uri->is_string()) {
    return name + " uri is not a string";
  } else if (is_data_uri(uri->get_ref<const std::string&>())) {
    std::optional<std::vector<unsigned char>> data =
        decode_data_uri(uri->get_ref<const std::string&>());
    if (!data) return name + " has a data: URI that is not base64";
    source.data = std::move(*data);
    available = source.data.size();
  } else {
    const std::string& reference = uri->get_ref<const std::string&>();
    if (std::optional<std::string> why = folder_.reference_refusal(reference)) {
      return name + " uri '" + reference + "' " + *why;
    }
    source.file = folder_.resolve(reference);
    std::error_code ec;
    available = std::filesystem::file_size(source.file, ec);
    if (ec) return name + " uri '" + reference + "' cannot be read";
  }
  if (source.declared > available) {
    return name + " declares byteLength " + std::to_string(source.declared) +
           " but its data holds " + std::to_string(available) + " bytes";
  }
  return std::nullopt;
}

std::optional<std::string> GltfBuffers::byte_length(std::uint64_t index, std::uint64_t& length) {
  auto found = sources_.find(index);
  if (found == sources_.end()) {
    Source source;
    if (std::optional<std::string> bad = open(index, source)) return bad;
    found = sources_.emplace(index, std::move(source)).first;
  }
  length = found->second.declared;
  return std::nullopt;
}

std::optional<std::string> GltfBuffers::read(std::uint64_t index, std::uint64_t offset,
                                             std::uint64_t length,
                                             std::vector<unsigned char>& out) {
  std::uint64_t declared = 0;
  if (std::optional<std::string> bad = byte_length(index, declared)) return bad;
  if (offset > declared || length > declared - offset) {
    return "bytes " + std::to_string(offset) + ".." + std::to_string(offset + length) +
           " lie outside buffer " + std::to_string(index) + " (" + std::to_string(declared) +
           " bytes)";
  }
  const Source& source = sources_.at(index);
  out.resize(static_cast<std::size_t>(length));
  if (source.file.empty()) {
    std::copy_n(source.data.begin() + static_cast<std::ptrdiff_t>(offset), length, out.begin());
    return std::nullopt;
  }
  std::ifstream in(source.file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(source.file_offset + offset));
  in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(length));
  if (static_cast<std::uint64_t>(in.gcount()) != length) {
    return "buffer " + std::to_string(index) + " could not be read";
  }
  return std::nullopt;
}

}  // namespace softplan::detail
