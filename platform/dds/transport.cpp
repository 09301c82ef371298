#include "platform/dds/transport.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>

namespace adit::dds {
namespace {

// Cyclone's default port mapping (7400 + 250 x domain + offsets) leaves no room above 232.
constexpr int kMaxDomainId = 232;
// Cyclone's access control parser refuses domain ids above 230 in governance/permissions.
constexpr int kMaxSecureDomainId = 230;

// Domains this process created with dds_create_domain, shared by all of its participants
// (publisher and monitor in one test process), deleted with the last of them.
struct DomainEntry {
  dds_entity_t domain = 0;
  int refs = 0;
  bool shm = false;
};
std::mutex& domain_mutex() {
  static std::mutex m;
  return m;
}
std::map<int, DomainEntry>& domain_table() {
  static std::map<int, DomainEntry> table;
  return table;
}

bool env_shm_off() {
  const char* v = std::getenv("ADIT_DDS_SHM");
  return v != nullptr && (std::strcmp(v, "off") == 0 || std::strcmp(v, "0") == 0);
}

// Whether the user's CYCLONEDDS_URI (XML text or file://) seems to enable SharedMemory.
// Only used for a warning, so a rough text search is enough.
bool user_config_mentions_shm(const char* uri) {
  std::string text;
  const char* rest = uri;
  while (*rest != '\0') {
    const char* comma = std::strchr(rest, ',');
    std::string item = comma ? std::string(rest, static_cast<std::size_t>(comma - rest)) : rest;
    if (item.rfind("file://", 0) == 0) {
      if (std::FILE* f = std::fopen(item.substr(7).c_str(), "rb")) {
        char buf[4096];
        std::size_t n = 0;
        while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
        std::fclose(f);
      }
    } else {
      text += item;
    }
    if (comma == nullptr) break;
    rest = comma + 1;
  }
  const std::size_t at = text.find("<SharedMemory");
  if (at == std::string::npos) return false;
  const std::size_t enable = text.find("<Enable>", at);
  return enable != std::string::npos && text.compare(enable + 8, 4, "true") == 0;
}

}  // namespace

Expected<int> parse_domain_id(const char* text, const char* what) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno != 0 || v < 0 || v > kMaxDomainId) {
    return make_error(std::string(what) + "='" + text + "': expected an integer 0.." +
                      std::to_string(kMaxDomainId));
  }
  return static_cast<int>(v);
}

Expected<int> domain_id_from_env() {
  const char* v = std::getenv("ROS_DOMAIN_ID");
  if (v == nullptr || *v == '\0') return 0;
  return parse_domain_id(v, "ROS_DOMAIN_ID");
}

bool roudi_alive(const char* prefix) noexcept {
  char path[sizeof(sockaddr_un::sun_path)];
  if (std::snprintf(path, sizeof path, "%siox-unique-roudi.lock", prefix) >=
      static_cast<int>(sizeof path)) {
    return false;
  }
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;  // no lock file: RouDi never ran (or cleaned up)
  bool held = false;
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
    ::flock(fd, LOCK_UN);  // we got it: nobody holds it, the file is stale
  } else {
    held = errno == EWOULDBLOCK;
  }
  ::close(fd);
  if (!held) return false;

  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (std::snprintf(addr.sun_path, sizeof addr.sun_path, "%sroudi", prefix) >=
      static_cast<int>(sizeof addr.sun_path)) {
    return false;
  }
  const int s = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (s < 0) return false;
  // A datagram connect() sends nothing: it only checks that someone is bound to the path
  // (ECONNREFUSED for a stale socket file).
  const bool ok = ::connect(s, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  ::close(s);
  return ok;
}

std::string builtin_config_xml(bool with_shm) {
  std::string xml =
      "<CycloneDDS><Domain Id=\"any\">"
      "<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces>"
      "</General>"
      "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
      "<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>"
      "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>";
  if (with_shm) {
    xml += "<SharedMemory><Enable>true</Enable><LogLevel>warn</LogLevel></SharedMemory>";
  }
  xml += "</Domain></CycloneDDS>";
  return xml;
}

const char* config_source_name(ConfigSource source) noexcept {
  return source == ConfigSource::kUser ? "user" : "builtin";
}

Expected<DdsParticipant> DdsParticipant::open(const DomainConfig& config) {
  DdsParticipant p;
  if (config.domain_id < 0) {
    Expected<int> id = domain_id_from_env();
    if (!id) return id.error();
    p.domain_id_ = *id;
  } else if (config.domain_id > kMaxDomainId) {
    return make_error("DDS domain id " + std::to_string(config.domain_id) +
                      ": expected 0.." + std::to_string(kMaxDomainId));
  } else {
    p.domain_id_ = config.domain_id;
  }
  const auto domain = static_cast<dds_domainid_t>(p.domain_id_);
  const bool secured = config.security.enabled();
  const bool shm_allowed = config.shm == ShmMode::kAuto && !env_shm_off() && !secured;
  // Security: every file checked before anything is created (errors name the file).
  dds_qos_t* qos = nullptr;
  if (secured && p.domain_id_ > kMaxSecureDomainId) {
    return make_error("--security: DDS domain " + std::to_string(p.domain_id_) +
                      ": Cyclone DDS's access control takes domains 0.." + std::to_string(kMaxSecureDomainId) +
                      " only (the keystore's governance covers those)");
  }
  if (secured) {
    Expected<SecurityFiles> files = check_security_files(config.security);
    if (!files) return files.error();
    Expected<dds_qos_t*> q = security_qos(*files);
    if (!q) return q.error();
    qos = *q;
  }
  struct QosFree {
    dds_qos_t* q;
    ~QosFree() { if (q != nullptr) dds_delete_qos(q); }
  } qos_free{qos};

  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri != nullptr && *uri != '\0') {
    p.source_ = ConfigSource::kUser;
    p.shm_configured_ = user_config_mentions_shm(uri);
    if (secured && p.shm_configured_) {
      return make_error("--security: CYCLONEDDS_URI enables SharedMemory, which bypasses DDS Security in "
                        "Cyclone DDS 0.10: take <SharedMemory> out of it");
    }
    if (p.shm_configured_ && !roudi_alive()) {
      std::fprintf(stderr,
                   "adit: warning: CYCLONEDDS_URI enables SharedMemory but no RouDi is "
                   "running: Cyclone DDS will wait 60 s for it, then abort\n");
    }
  } else {
    std::lock_guard<std::mutex> lock(domain_mutex());
    auto it = domain_table().find(p.domain_id_);
    if (it != domain_table().end()) {
      p.shm_configured_ = it->second.shm;
      if (secured && p.shm_configured_) {
        return make_error("--security: DDS domain " + std::to_string(p.domain_id_) +
                          " was opened with shared memory in this process, which bypasses DDS Security");
      }
    } else {
      const bool shm = shm_allowed && roudi_alive();
      const std::string xml = builtin_config_xml(shm);
      const dds_entity_t d = dds_create_domain(domain, xml.c_str());
      if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET) {
        return make_error("DDS domain " + std::to_string(p.domain_id_) +
                          ": dds_create_domain failed: " + dds_strretcode(d));
      }
      if (d < 0) {
        // Created before by someone else in this process (with its own configuration).
        std::fprintf(stderr, "adit: warning: DDS domain %d already exists in this process; "
                             "using its configuration\n", p.domain_id_);
      } else {
        it = domain_table().emplace(p.domain_id_, DomainEntry{d, 0, shm}).first;
      }
      p.shm_configured_ = shm;
    }
    if (it != domain_table().end()) {
      ++it->second.refs;
      p.holds_domain_ref_ = true;
    }
  }

  p.participant_ = dds_create_participant(domain, qos, nullptr);
  if (p.participant_ < 0) {
    const dds_entity_t rc = p.participant_;
    p.participant_ = 0;
    return make_error("DDS domain " + std::to_string(p.domain_id_) +
                      ": dds_create_participant failed: " + dds_strretcode(rc) +
                      (secured ? " (Cyclone DDS refused the --security files of identity '" +
                                     config.security.identity + "' in " + config.security.keystore +
                                     ": see its message above)"
                       : p.source_ == ConfigSource::kUser ? " (check CYCLONEDDS_URI)" : ""));
  }
  p.secured_ = secured;
  if (config.log) {
    std::fprintf(stderr, "adit: DDS domain %d, %s configuration%s, %s, shared memory %s\n",
                 p.domain_id_, config_source_name(p.source_),
                 p.source_ == ConfigSource::kUser ? " (CYCLONEDDS_URI)" : " (loopback)",
                 secured ? ("DDS Security on (identity '" + config.security.identity + "')").c_str()
                         : "DDS Security off",
                 secured && p.source_ == ConfigSource::kBuiltin ? "off (DDS Security: Cyclone 0.10's shared memory bypasses it)"
                 : p.source_ == ConfigSource::kUser
                     ? (p.shm_configured_ ? "enabled by CYCLONEDDS_URI" : "not configured")
                 : p.shm_configured_ ? "enabled (RouDi alive)"
                 : shm_allowed       ? "off (no live RouDi)"
                                     : "off (ADIT_DDS_SHM=off)");
  }
  return p;
}

DdsParticipant::DdsParticipant(DdsParticipant&& other) noexcept { *this = std::move(other); }

DdsParticipant& DdsParticipant::operator=(DdsParticipant&& other) noexcept {
  if (this != &other) {
    close();
    participant_ = other.participant_;
    domain_id_ = other.domain_id_;
    source_ = other.source_;
    shm_configured_ = other.shm_configured_;
    holds_domain_ref_ = other.holds_domain_ref_;
    secured_ = other.secured_;
    other.participant_ = 0;
    other.holds_domain_ref_ = false;
  }
  return *this;
}

DdsParticipant::~DdsParticipant() { close(); }

void DdsParticipant::close() noexcept {
  if (participant_ > 0) dds_delete(participant_);
  participant_ = 0;
  if (holds_domain_ref_) {
    holds_domain_ref_ = false;
    std::lock_guard<std::mutex> lock(domain_mutex());
    auto it = domain_table().find(domain_id_);
    if (it != domain_table().end() && --it->second.refs == 0) {
      dds_delete(it->second.domain);
      domain_table().erase(it);
    }
  }
}

}  // namespace adit::dds
