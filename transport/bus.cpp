#include "transport/bus.h"

#include <stdexcept>
#include <string>

#include "transport/detail/adapters.h"
#include "transport/detail/network.h"

namespace farm::transport {

bool is_run_control(Topic topic) {
  return topic == Topic::kAnnounce || topic == Topic::kStart || topic == Topic::kStop ||
         topic == Topic::kParticipantReport;
}

bool is_per_turbine(Topic topic) {
  return topic == Topic::kTurbineMeasurement || topic == Topic::kTurbineTrim ||
         topic == Topic::kFarmReference;
}

bool is_turbine_output(Topic topic) {
  return topic == Topic::kTurbineCommand || topic == Topic::kTurbineStatus;
}

std::string turbine_partition(std::uint16_t turbine_id) {
  return "farm.turbine." + std::to_string(turbine_id);
}

void append_hex(std::string& out, const std::uint8_t* bytes, std::size_t n) {
  static constexpr char kDigits[] = "0123456789abcdef";
  for (std::size_t i = 0; i < n; ++i) {
    out += kDigits[bytes[i] >> 4];
    out += kDigits[bytes[i] & 0xf];
  }
}

std::string to_string(const ParticipantId& participant) {
  std::string out;
  for (std::size_t word = 0; word < 3; ++word) {
    if (word) out += '.';
    append_hex(out, participant.data() + 4 * word, 4);
  }
  return out;
}

std::string to_string(const WriterId& writer) {
  std::string out = to_string(writer.participant) + ":";
  append_hex(out, writer.entity.data(), writer.entity.size());
  return out;
}

std::string_view to_string(Vendor vendor) {
  switch (vendor) {
    case Vendor::kInProcess:
      return "inproc";
    case Vendor::kFast:
      return "fast";
    case Vendor::kCyclone:
      return "cyclone";
  }
  return "unknown";
}

Vendor parse_vendor(std::string_view text) {
  if (text == "inproc") return Vendor::kInProcess;
  if (text == "fast") return Vendor::kFast;
  if (text == "cyclone") return Vendor::kCyclone;
  throw std::invalid_argument("unknown transport vendor '" + std::string(text) +
                              "' (expected inproc, fast or cyclone)");
}

std::string_view to_string(Network network) {
  switch (network) {
    case Network::kLoopback:
      return "loopback";
    case Network::kPeers:
      return "peers";
    case Network::kMulticast:
      return "multicast";
  }
  return "unknown";
}

Network parse_network(std::string_view text) {
  if (text == "loopback") return Network::kLoopback;
  if (text == "peers") return Network::kPeers;
  if (text == "multicast") return Network::kMulticast;
  throw std::invalid_argument("unknown DDS network '" + std::string(text) +
                              "' (expected loopback, peers or multicast)");
}

std::unique_ptr<Bus> make_bus(const BusOptions& options) {
  detail::validate_options(options);
  if (options.security && options.vendor != Vendor::kInProcess)
    check_security_files(*options.security);
  switch (options.vendor) {
    case Vendor::kInProcess:
      return detail::make_inprocess_bus(options);
    case Vendor::kFast:
      return detail::make_fast_bus(options);
    case Vendor::kCyclone:
      return detail::make_cyclone_bus(options);
  }
  throw std::invalid_argument("unknown transport vendor " +
                              std::to_string(static_cast<int>(options.vendor)));
}

}  // namespace farm::transport
