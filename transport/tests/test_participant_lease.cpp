// The participant lease each bus announces on the wire, read by a bare Fast DDS participant (its
// ParticipantProxyData): an hour in a lock-step run for both vendors (qos.h,
// kLockStepParticipantLease: no remote participant's lease timer comes due in a run, so Debian's
// Fast DDS 2.9.1 cannot abort on one that fires while the participant is removed), the vendor's
// default (tens of seconds) in real time, where a lost participant must be dropped.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "transport/bus.h"
#include "transport_test_support.h"

namespace farm::transport::testing {
namespace {

namespace dds = eprosima::fastdds::dds;

// Records every discovered participant's announced lease, by name.
class LeaseRecorder final : public dds::DomainParticipantListener {
 public:
  void on_participant_discovery(
      dds::DomainParticipant* /*participant*/,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT)
      return;
    std::lock_guard lock(mutex_);
    leases_s_[info.info.m_participantName.to_string()] = info.info.m_leaseDuration.to_ns() * 1e-9;
    changed_.notify_all();
  }
  // The lease of `name` once discovered (a generous deadline), or a negative value.
  double lease_s_of(const std::string& name) {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, kGenerous, [&] { return leases_s_.count(name) > 0; });
    const auto it = leases_s_.find(name);
    return it == leases_s_.end() ? -1.0 : it->second;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, double> leases_s_;
};

struct Case {
  Vendor vendor;
  bool real_time;
};

class ParticipantLease : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    // First, so that it takes participant index 0, which every bus of the domain probes.
    dds::DomainParticipantQos pq = dds::PARTICIPANT_QOS_DEFAULT;
    pq.name("lease-probe");
    pq.transport().use_builtin_transports = false;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    pq.transport().user_transports.push_back(udp);
    eprosima::fastrtps::rtps::Locator_t peer;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, "127.0.0.1");
    pq.wire_protocol().builtin.initialPeersList.push_back(peer);
    probe_ = dds::DomainParticipantFactory::get_instance()->create_participant(lease_.id(), pq,
                                                                               &recorder_);
    ASSERT_NE(probe_, nullptr);
  }
  void TearDown() override {
    if (probe_) dds::DomainParticipantFactory::get_instance()->delete_participant(probe_);
  }
  DomainLease lease_ = lease_domain();
  LeaseRecorder recorder_;
  dds::DomainParticipant* probe_ = nullptr;
};

TEST_P(ParticipantLease, LockStepAnnouncesAnHourRealTimeTheVendorDefault) {
  BusOptions o = options(GetParam().vendor, lease_.id(), "lease-target");
  o.real_time = GetParam().real_time;
  auto bus = make_bus(o);
  const double lease_s = recorder_.lease_s_of("lease-target");
  ASSERT_GT(lease_s, 0.0) << "the probe never discovered the bus";
  if (GetParam().real_time) {
    EXPECT_GE(lease_s, 5.0);
    EXPECT_LE(lease_s, 60.0);
  } else {
    EXPECT_EQ(lease_s, 3600.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Vendors, ParticipantLease,
                         ::testing::Values(Case{Vendor::kFast, false}, Case{Vendor::kFast, true},
                                           Case{Vendor::kCyclone, false},
                                           Case{Vendor::kCyclone, true}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return std::string(info.param.vendor == Vendor::kFast ? "Fast"
                                                                                 : "Cyclone") +
                                  (info.param.real_time ? "RealTime" : "LockStep");
                         });

}  // namespace
}  // namespace farm::transport::testing
