#include "mpi/cost_breakdown_codec.h"

#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace usvtune {
namespace {

// The doubles in a fixed order; a field added to CostBreakdown must be
// added here too (cost_breakdown_codec_test sets every field).
constexpr int kDoubles = 7;
std::array<double*, kDoubles> Doubles(CostBreakdown& b) {
  return {&b.error, &b.effort, &b.rate, &b.penalty, &b.total, &b.t_fail, &b.spectral_radius};
}

template <class T>
void Put(const T& v, std::vector<char>* out) {
  const char* p = reinterpret_cast<const char*>(&v);
  out->insert(out->end(), p, p + sizeof(T));
}

template <class T>
T Take(std::span<const char> bytes, std::size_t* at) {
  if (bytes.size() - *at < sizeof(T))
    throw std::runtime_error("DecodeCostBreakdowns: the bytes end inside a cost");
  T v;
  std::memcpy(&v, bytes.data() + *at, sizeof(T));
  *at += sizeof(T);
  return v;
}

}  // namespace

void EncodeCostBreakdowns(std::span<const CostBreakdown> items, std::vector<char>* out) {
  for (CostBreakdown b : items) {
    Put(static_cast<std::int32_t>(b.status), out);
    Put(static_cast<std::uint8_t>(b.simulated), out);
    for (double* d : Doubles(b)) Put(*d, out);
    Put(static_cast<std::uint64_t>(b.message.size()), out);
    out->insert(out->end(), b.message.begin(), b.message.end());
  }
}

void DecodeCostBreakdowns(std::span<const char> bytes, std::span<CostBreakdown> items) {
  std::size_t at = 0;
  for (CostBreakdown& b : items) {
    b.status = static_cast<CostStatus>(Take<std::int32_t>(bytes, &at));
    b.simulated = Take<std::uint8_t>(bytes, &at) != 0;
    for (double* d : Doubles(b)) *d = Take<double>(bytes, &at);
    const auto length = Take<std::uint64_t>(bytes, &at);
    if (bytes.size() - at < length)
      throw std::runtime_error("DecodeCostBreakdowns: the bytes end inside a message");
    b.message.assign(bytes.data() + at, length);
    at += length;
  }
  if (at != bytes.size())
    throw std::runtime_error("DecodeCostBreakdowns: bytes left after the last cost");
}

}  // namespace usvtune
