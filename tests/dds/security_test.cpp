// DDS Security in one process: the keystore `adit keys init` makes passes the checks and
// Cyclone's plugins, each role may create only the endpoints its permissions grant (a
// monitor cannot publish odometry), and every damaged, foreign or expired file is refused
// before a participant exists, with the file named. Domain 170. Cross-process behaviour
// (who hears whom) is in tests/scripts/security_cases.py.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "platform/dds/keystore.h"
#include "platform/dds/security.h"
#include "platform/dds/topics.h"
#include "platform/dds/transport.h"
#include "platform/dds/vehicle_topics.h"
#include "tests/tests_support/test_support.h"

namespace adit::dds {
namespace {

namespace fs = std::filesystem;
constexpr int kDomain = 170;

class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string(test::make_temp_dir());
    ASSERT_TRUE(keystore_init(*root_ + "/keys", 365));
    ASSERT_TRUE(keystore_init(*root_ + "/other", 365));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
    root_ = nullptr;
  }
  static std::string keys() { return *root_ + "/keys"; }
  static std::string other() { return *root_ + "/other"; }
  // A copy of the keystore to damage.
  static std::string copy_keys(const std::string& name) {
    const std::string dir = *root_ + "/" + name;
    fs::copy(keys(), dir, fs::copy_options::recursive);
    return dir;
  }
  static DomainConfig secured(const std::string& dir, const std::string& identity) {
    DomainConfig dc;
    dc.domain_id = kDomain;
    dc.log = false;
    dc.security = SecurityConfig{dir, identity};
    return dc;
  }
  static std::string* root_;
};
std::string* SecurityTest::root_ = nullptr;

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}
std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;  // (an istreambuf_iterator copy trips GCC 12's -Wnull-dereference)
  text << in.rdbuf();
  return text.str();
}

TEST_F(SecurityTest, KeystoreHasTheSrosLayoutAndRefusesToBeOverwritten) {
  for (const char* f : {"public/identity_ca.cert.pem", "public/permissions_ca.cert.pem",
                        "private/identity_ca.key.pem", "private/permissions_ca.key.pem",
                        "enclaves/governance.p7s", "enclaves/governance.xml"}) {
    EXPECT_TRUE(fs::is_regular_file(keys() + "/" + f)) << f;
  }
  for (const char* id : {"planner", "vehicle", "monitor"}) {
    EXPECT_TRUE(check_security_files(SecurityConfig{keys(), id})) << id;
  }
  const Status again = keystore_init(keys(), 365);
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find("refusing to overwrite"), std::string::npos) << again.error().message;
  EXPECT_NE(governance_xml().find("<allow_unauthenticated_participants>false"), std::string::npos);
}

TEST_F(SecurityTest, EachRoleGetsOnlyTheEndpointsItsPermissionsGrant) {
  // A monitor may read telemetry, and may neither publish nor even declare odometry.
  auto monitor = DdsParticipant::open(secured(keys(), "monitor"));
  ASSERT_TRUE(monitor) << monitor.error().message;
  EXPECT_TRUE(monitor->secured());
  EXPECT_FALSE(monitor->shm_configured());
  const dds_entity_t stats = create_topic(monitor->handle(), Topic::kDeadlineStats);
  ASSERT_GT(stats, 0);
  EXPECT_GT(dds_create_reader(monitor->handle(), stats, nullptr, nullptr), 0);
  auto odom = create_vehicle_writer(monitor->handle(), VehicleTopic::kOdom, "");
  ASSERT_FALSE(odom);
  EXPECT_NE(odom.error().message.find("rt/odom"), std::string::npos) << odom.error().message;
  EXPECT_NE(odom.error().message.find("Not Allowed By Security"), std::string::npos) << odom.error().message;
  EXPECT_FALSE(create_vehicle_writer(monitor->handle(), VehicleTopic::kSetpoint, "ns1"));
  EXPECT_LT(dds_create_writer(monitor->handle(), stats, nullptr, nullptr), 0);  // read only
  monitor->close();

  // The planner reads odometry but cannot write it; the vehicle writes it.
  auto planner = DdsParticipant::open(secured(keys(), "planner"));
  ASSERT_TRUE(planner) << planner.error().message;
  EXPECT_TRUE(create_vehicle_reader(planner->handle(), VehicleTopic::kOdom, "ns1"));
  EXPECT_FALSE(create_vehicle_writer(planner->handle(), VehicleTopic::kOdom, "ns1"));
  EXPECT_TRUE(create_vehicle_writer(planner->handle(), VehicleTopic::kSetpoint, "ns1"));
  planner->close();
  auto vehicle = DdsParticipant::open(secured(keys(), "vehicle"));
  ASSERT_TRUE(vehicle) << vehicle.error().message;
  EXPECT_TRUE(create_vehicle_writer(vehicle->handle(), VehicleTopic::kOdom, "ns1"));
  EXPECT_FALSE(create_vehicle_writer(vehicle->handle(), VehicleTopic::kSetpoint, "ns1"));
}

TEST_F(SecurityTest, AddedIdentityGetsExactlyItsTopics) {
  IdentityGrant logger{"logger", {}, {"rt/*/adit/deadline_stats"}};
  ASSERT_TRUE(keystore_add(keys(), logger, 30));
  EXPECT_FALSE(keystore_add(keys(), logger, 30));  // exists
  auto p = DdsParticipant::open(secured(keys(), "logger"));
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_GT(create_topic(p->handle(), Topic::kDeadlineStats, "ns1"), 0);
  EXPECT_LT(create_topic(p->handle(), Topic::kDeadlineMiss, "ns1"), 0);
}

// Each damage: the check fails before any participant, naming the damaged file.
TEST_F(SecurityTest, BadFilesAreRefusedNamingTheFile) {
  struct Case {
    const char* name;
    const char* file;  // in enclaves/monitor
    void (*damage)(const std::string& enclave, const std::string& other_enclave);
    const char* says;
  };
  const Case cases[] = {
      {"missing", "key.pem", [](const std::string& e, const std::string&) { fs::remove(e + "/key.pem"); },
       "No such file"},
      {"garbage", "cert.pem", [](const std::string& e, const std::string&) { write(e + "/cert.pem", "junk\n"); },
       "not a PEM certificate"},
      {"other_ca_cert", "cert.pem",
       [](const std::string& e, const std::string& o) { fs::copy_file(o + "/cert.pem", e + "/cert.pem",
                                                                        fs::copy_options::overwrite_existing); },
       "not signed by the identity CA"},
      {"wrong_key", "key.pem",
       [](const std::string& e, const std::string& o) { fs::copy_file(o + "/key.pem", e + "/key.pem",
                                                                        fs::copy_options::overwrite_existing); },
       "does not match"},
      {"tampered_governance", "governance.p7s",
       [](const std::string& e, const std::string&) {
         std::string t = read(e + "/governance.p7s");
         const std::size_t at = t.find("<allow_unauthenticated_participants>false");
         ASSERT_NE(at, std::string::npos);
         t.replace(at, 41, "<allow_unauthenticated_participants>true ");
         write(e + "/governance.p7s", t);
       },
       "not signed by the permissions CA"},
      {"foreign_permissions", "permissions.p7s",
       [](const std::string& e, const std::string& o) { fs::copy_file(o + "/permissions.p7s", e + "/permissions.p7s",
                                                                        fs::copy_options::overwrite_existing); },
       "not signed by the permissions CA"},
      {"other_identitys_permissions", "permissions.p7s",
       [](const std::string& e, const std::string&) {
         fs::copy_file(e + "/../planner/permissions.p7s", e + "/permissions.p7s", fs::copy_options::overwrite_existing);
       },
       "grants nothing"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string dir = copy_keys(c.name);
    c.damage(dir + "/enclaves/monitor", other() + "/enclaves/monitor");
    auto checked = check_security_files(SecurityConfig{dir, "monitor"});
    ASSERT_FALSE(checked);
    const std::string& m = checked.error().message;
    EXPECT_NE(m.find(std::string("enclaves/monitor/") + c.file), std::string::npos) << m;
    EXPECT_NE(m.find(c.says), std::string::npos) << m;
    auto opened = DdsParticipant::open(secured(dir, "monitor"));  // never an open participant instead
    ASSERT_FALSE(opened);
    EXPECT_EQ(opened.error().message, m);
  }
}

TEST_F(SecurityTest, ExpiredCertificateIsRefused) {
  const long long in_400_days = static_cast<long long>(std::time(nullptr)) + 400LL * 86400;
  auto checked = check_security_files(SecurityConfig{keys(), "vehicle"}, in_400_days);
  ASSERT_FALSE(checked);
  EXPECT_NE(checked.error().message.find("expired"), std::string::npos) << checked.error().message;
  EXPECT_NE(checked.error().message.find(".pem"), std::string::npos) << checked.error().message;
}

TEST_F(SecurityTest, UnknownIdentityOrKeystoreIsNamed) {
  auto none = check_security_files(SecurityConfig{*root_ + "/nothing", "planner"});
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("/nothing"), std::string::npos);
  auto who = check_security_files(SecurityConfig{keys(), "stranger"});
  ASSERT_FALSE(who);
  EXPECT_NE(who.error().message.find("enclaves/stranger"), std::string::npos);
}

}  // namespace
}  // namespace adit::dds
