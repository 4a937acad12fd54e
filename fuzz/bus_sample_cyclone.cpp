// Cyclone DDS's side of fuzz_bus_sample (bus_sample_vendors.h).
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/q_protocol.h>

#include "cyclone/farm_wire.h"
#include "fuzz/bus_sample_vendors.h"

namespace farm::fuzz {

template <class T>
std::optional<T> cyclone_deserialize(const std::uint8_t* data, std::size_t size) {
  using W = transport::cyclone_wire::Wire<T>;
  if (size < 4 || size > 0xfffffff0u) return std::nullopt;
  const unsigned encoding = (static_cast<unsigned>(data[0]) << 8) | data[1];
  std::uint32_t xcdr = 0;
  bool big_endian = false;
  switch (encoding) {
    case 0x0000:  // CDR_BE
    case 0x0001:  // CDR_LE
      xcdr = CDR_ENC_VERSION_1;
      big_endian = encoding == 0x0000;
      break;
    case 0x0006:  // CDR2_BE
    case 0x0007:  // CDR2_LE
      xcdr = CDR_ENC_VERSION_2;
      big_endian = encoding == 0x0006;
      break;
    default:
      return std::nullopt;
  }
  const bool bswap = big_endian != (DDSRT_ENDIAN == DDSRT_BIG_ENDIAN);
  // A copy: normalize swaps in place. One byte more, so that data() is never null.
  std::vector<char> body(data + 4, data + size);
  const auto n = static_cast<std::uint32_t>(body.size());
  body.push_back(0);
  std::uint32_t offset = 0;
  const std::uint32_t* ops = W::desc()->m_ops;
  if (!dds_stream_normalize_data(body.data(), &offset, n, bswap, xcdr, ops)) return std::nullopt;
  dds_istream_t is;
  dds_istream_init(&is, n, body.data(), xcdr);
  typename W::Type wire{};
  (void)dds_stream_read(&is, reinterpret_cast<char*>(&wire), ops);
  dds_istream_fini(&is);
  T out;
  transport::cyclone_wire::from_wire(wire, out);
  return out;
}

template <class T>
std::vector<std::uint8_t> cyclone_serialize(const T& s) {
  using W = transport::cyclone_wire::Wire<T>;
  typename W::Type wire{};
  transport::cyclone_wire::to_wire(s, wire);
  dds_ostream_t os;
  dds_ostream_init(&os, 0, CDR_ENC_VERSION_1);
  (void)dds_stream_write(&os, reinterpret_cast<const char*>(&wire), W::desc()->m_ops);
  const std::uint8_t native = DDSRT_ENDIAN == DDSRT_BIG_ENDIAN ? 0x00 : 0x01;
  std::vector<std::uint8_t> out = {0x00, native, 0x00, 0x00};
  out.insert(out.end(), os.m_buffer, os.m_buffer + os.m_index);
  dds_ostream_fini(&os);
  return out;
}

#define FARM_FUZZ_CYCLONE(T)                                                          \
  template std::optional<T> cyclone_deserialize<T>(const std::uint8_t*, std::size_t); \
  template std::vector<std::uint8_t> cyclone_serialize<T>(const T&);
FARM_FUZZ_CYCLONE(transport::TurbineMeasurement)
FARM_FUZZ_CYCLONE(transport::TurbineCommand)
FARM_FUZZ_CYCLONE(transport::FarmReference)
FARM_FUZZ_CYCLONE(transport::TurbineStatus)
FARM_FUZZ_CYCLONE(transport::PlantRecord)
FARM_FUZZ_CYCLONE(transport::StatusRecord)
FARM_FUZZ_CYCLONE(transport::Announce)

}  // namespace farm::fuzz
