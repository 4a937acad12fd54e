#pragma once
// The two vendors' (de)serializers for fuzz_bus_sample, one translation unit each: Fast DDS's
// and Cyclone DDS's headers cannot meet in one (Cyclone's ddsi macros, PID_PAD and the others,
// break Fast DDS's ParameterId enumeration), which is also why transport/ keeps them apart.
//
// *_deserialize(bytes, size): the payload as it travels, its 4-byte encapsulation header first,
// through the vendor's receive-side code; nullopt if the vendor drops it, else the plain struct
// (from_wire, as the adapters do) that a reader takes.
//  * Fast DDS: Wire<T>::Support::deserialize, the generated PubSubType (fastddsgen) behind
//    fast_wire's Guarded. The DataReader hands a sample out whatever deserialize returns, so
//    this never returns nullopt: a refused payload is the default sample Guarded leaves.
//  * Cyclone DDS: the encapsulation header (CDR or CDR2, either byte order; Cyclone drops any
//    other), then dds_stream_normalize_data with the ops of the generated topic descriptor
//    (idlc): the check Cyclone runs on every received payload before a reader can take it (it
//    swaps to native order and refuses a short payload, a string past its bound or without its
//    NUL, a boolean other than 0 or 1), then dds_stream_read.
// *_serialize(sample): the bytes the vendor sends for it (XCDR1, native byte order); empty if
// it cannot.
// Instantiated for TurbineMeasurement, TurbineCommand, FarmReference, TurbineStatus,
// PlantRecord, StatusRecord and Announce.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace farm::fuzz {

template <class T>
std::optional<T> fast_deserialize(const std::uint8_t* data, std::size_t size);
template <class T>
std::optional<T> cyclone_deserialize(const std::uint8_t* data, std::size_t size);
template <class T>
std::vector<std::uint8_t> fast_serialize(const T& sample);
template <class T>
std::vector<std::uint8_t> cyclone_serialize(const T& sample);

}  // namespace farm::fuzz
