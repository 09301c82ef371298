#pragma once
// DdsParticipant: the one way adit joins a DDS domain. Decides the transport at start-up:
//  - CYCLONEDDS_URI set and non-empty: the user's configuration, used as is (source kUser);
//  - else the built-in loopback configuration (source kBuiltin): interface lo with multicast
//    forced on, unicast discovery to 127.0.0.1, participant index auto up to 32, so that it
//    discovers (and is discovered by) both loopback variants of the DDS notes; iceoryx shared
//    memory is added only when a live RouDi is detected, because with SHM enabled and no
//    RouDi, participant creation blocks 60 s and then aborts the process.
// Domain id: explicit, or ROS_DOMAIN_ID (default 0). ADIT_DDS_SHM=off in the environment
// (or ShmMode::kOff) keeps shared memory out of the built-in configuration.
// Within one process, all built-in-config participants of a domain share the domain (and
// so the SHM choice) of the first one opened; it is deleted with the last of them.
// With config.security set (security.h): the identity's files are checked first (an Error
// naming the file, never an open participant instead), shared memory is left out (Cyclone
// 0.10's iceoryx path bypasses DDS Security) and the participant gets the dds.sec.* QoS.
// Thread-safety: open() and the destructor may be called from any thread (a process-wide
// mutex guards the domain table); the handle is used by one owner.
#include <dds/dds.h>

#include <string>

#include "memory/expected.h"
#include "platform/dds/security.h"

namespace adit::dds {

enum class ShmMode { kAuto, kOff };
enum class ConfigSource { kBuiltin, kUser };

struct DomainConfig {
  int domain_id = -1;          // -1: ROS_DOMAIN_ID, or 0 when unset
  ShmMode shm = ShmMode::kAuto;
  bool log = true;             // one line on stderr naming the choice
  SecurityConfig security{};   // keystore empty: an open participant
};

// ROS_DOMAIN_ID parsed: unset or empty -> 0; an integer 0..232 (Cyclone's default port
// mapping stops there) -> it; anything else -> an Error naming the value.
Expected<int> domain_id_from_env();
Expected<int> parse_domain_id(const char* text, const char* what);

// True when an iceoryx RouDi process is running: its unique lock file
// (<prefix>iox-unique-roudi.lock) is held (flock -n fails) and its datagram socket
// (<prefix>roudi) accepts connect(). Stale files of a killed RouDi give false.
// prefix: iceoryx's IOX_LOCK_FILE_PATH_PREFIX, "/tmp/"; tests pass their own directory.
bool roudi_alive(const char* prefix = "/tmp/") noexcept;

// The built-in loopback configuration, with <SharedMemory> when with_shm.
std::string builtin_config_xml(bool with_shm);

class DdsParticipant {
 public:
  static Expected<DdsParticipant> open(const DomainConfig& config);

  DdsParticipant(DdsParticipant&& other) noexcept;
  DdsParticipant& operator=(DdsParticipant&& other) noexcept;
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;
  ~DdsParticipant();

  dds_entity_t handle() const noexcept { return participant_; }
  int domain_id() const noexcept { return domain_id_; }
  ConfigSource source() const noexcept { return source_; }
  // The configuration enables iceoryx (built-in: RouDi was alive at open; user: unknown,
  // true, check dds_is_shared_memory_available() on the endpoints).
  bool shm_configured() const noexcept { return shm_configured_; }
  bool secured() const noexcept { return secured_; }  // opened with DDS Security
  // Deletes every entity of this participant; idempotent.
  void close() noexcept;

 private:
  DdsParticipant() = default;
  dds_entity_t participant_ = 0;
  int domain_id_ = 0;
  ConfigSource source_ = ConfigSource::kBuiltin;
  bool shm_configured_ = false;
  bool holds_domain_ref_ = false;
  bool secured_ = false;
};

const char* config_source_name(ConfigSource source) noexcept;  // "builtin" / "user"

}  // namespace adit::dds
