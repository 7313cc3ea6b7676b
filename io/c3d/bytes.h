#pragma once
// The C3D reader's view of a file: its bytes, the 512-byte blocks and the three processor byte
// orders. Internal to io/c3d (see io/c3d_reader.h for the public entry).
#include <bit>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace markerlab::c3d {

// The file's bytes overwrite a new buffer at once: this allocator leaves it uninitialised
// instead of zeroing it first (a pass over megabytes, and the pages faulted in by the memset).
template <typename T>
struct UninitialisedAllocator : std::allocator<T> {
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;  // default-initialised: left as it is for a byte
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
using Bytes = std::vector<unsigned char, UninitialisedAllocator<unsigned char>>;

constexpr std::size_t kBlock = 512;

enum class Processor { Intel, Dec, Mips };

// All that the header and the parameters can reach: the parameters end before the point data,
// and header word 9 names at most block 65535.
constexpr std::size_t kStartBytes = std::size_t{65536} * kBlock;

// A C3D file open for reading: its start at once, a long take's point data in pieces, so that
// the file's bytes are never held beside all of the take's samples (1.1 GB and 1.6 GiB for
// 1M frames of 72 points).
class FileReader {
 public:
  // FileError for a missing file, a folder or one that cannot be opened.
  explicit FileReader(const std::filesystem::path& path);
  std::size_t size() const { return size_; }
  // Bytes [offset, offset + count) into `out` (resized); FileError naming `where` (the part of
  // the file, for the message) when the read fails or the file ends first.
  void read(std::size_t offset, std::size_t count, Bytes& out, const std::string& where);

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  std::size_t size_ = 0;
};

// The byte order is explicit rather than "host order plus swap", so that the reader does not
// depend on the machine it runs on; compilers turn these into one load (and a bswap).
template <Processor P>
std::uint16_t loadU16(const unsigned char* b) {
  if constexpr (P == Processor::Mips)
    return static_cast<std::uint16_t>(b[0] << 8 | b[1]);
  else
    return static_cast<std::uint16_t>(b[0] | b[1] << 8);
}

template <Processor P>
std::int16_t loadI16(const unsigned char* b) {
  return static_cast<std::int16_t>(loadU16<P>(b));
}

template <Processor P>
float loadF32(const unsigned char* b) {
  const auto u = [b](int i) { return static_cast<std::uint32_t>(b[i]); };
  std::uint32_t bits;
  if constexpr (P == Processor::Mips)
    bits = u(0) << 24 | u(1) << 16 | u(2) << 8 | u(3);
  else if constexpr (P == Processor::Dec)  // VAX F: the 16-bit words are in the other order
    bits = u(2) | u(3) << 8 | u(0) << 16 | u(1) << 24;
  else
    bits = u(0) | u(1) << 8 | u(2) << 16 | u(3) << 24;
  const float value = std::bit_cast<float>(bits);
  // VAX F has exponent bias 129 against IEEE's 127 (with a hidden 0.1 instead of 1.): a
  // factor of 4, exact in binary.
  if constexpr (P == Processor::Dec)
    return value * 0.25f;
  else
    return value;
}

// Run-time dispatch for the header and parameters; the point data loop is instantiated per
// processor instead (see points.h).
struct Decoder {
  Processor processor = Processor::Intel;

  std::uint16_t u16(const unsigned char* b) const {
    return processor == Processor::Mips ? loadU16<Processor::Mips>(b)
                                        : loadU16<Processor::Intel>(b);
  }
  std::int16_t i16(const unsigned char* b) const { return static_cast<std::int16_t>(u16(b)); }
  float f32(const unsigned char* b) const {
    switch (processor) {
      case Processor::Dec:
        return loadF32<Processor::Dec>(b);
      case Processor::Mips:
        return loadF32<Processor::Mips>(b);
      case Processor::Intel:
        break;
    }
    return loadF32<Processor::Intel>(b);
  }
};

}  // namespace markerlab::c3d
