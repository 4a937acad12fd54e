// Fast DDS's side of fuzz_bus_sample (bus_sample_vendors.h).
#include <cstring>

#include "fast/farm_wire.h"
#include "fuzz/bus_sample_vendors.h"

namespace farm::fuzz {

template <class T>
std::optional<T> fast_deserialize(const std::uint8_t* data, std::size_t size) {
  using W = transport::fast_wire::Wire<T>;
  if (size > 0xfffffff0u) return std::nullopt;
  typename W::Support support;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size + 1));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  typename W::Type wire;
  // The DataReader hands the sample out whatever deserialize() returns (ReadTakeCommand ignores
  // it; Guarded leaves a refused sample default-constructed): so does this.
  (void)support.deserialize(&payload, &wire);
  T out;
  transport::fast_wire::from_wire(wire, out);
  return out;
}

template <class T>
std::vector<std::uint8_t> fast_serialize(const T& s) {
  using W = transport::fast_wire::Wire<T>;
  typename W::Support support;
  typename W::Type wire;
  transport::fast_wire::to_wire(s, wire);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(support.getSerializedSizeProvider(&wire)());
  if (!support.serialize(&wire, &payload)) return {};
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

#define FARM_FUZZ_FAST(T)                                                          \
  template std::optional<T> fast_deserialize<T>(const std::uint8_t*, std::size_t); \
  template std::vector<std::uint8_t> fast_serialize<T>(const T&);
FARM_FUZZ_FAST(transport::TurbineMeasurement)
FARM_FUZZ_FAST(transport::TurbineCommand)
FARM_FUZZ_FAST(transport::FarmReference)
FARM_FUZZ_FAST(transport::TurbineStatus)
FARM_FUZZ_FAST(transport::PlantRecord)
FARM_FUZZ_FAST(transport::StatusRecord)
FARM_FUZZ_FAST(transport::Announce)

}  // namespace farm::fuzz
