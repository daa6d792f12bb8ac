#include "link_section.hpp"

#include <arpa/inet.h>

#include <filesystem>

namespace legato::config::detail {
namespace {

bool is_ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

std::string ipv4(const Value& v) {
  std::string s = v.string();
  if (!is_ipv4(s)) v.fail("must be an IPv4 address like 192.168.1.20, got '" + s + "'");
  return s;
}

std::uint16_t port(const Value& v) {
  const long long p = v.integer();
  if (p < 0 || p > 65535) v.fail("must be a UDP port in [0, 65535]");
  return static_cast<std::uint16_t>(p);
}

}  // namespace

link::LinkConfig read_link_section(const MapReader& top, const std::string& config_file) {
  const MapReader m = top.optional_map(
      "link", {"enabled", "bind_address", "bind_port", "peer_address", "peer_port",
               "allowed_sources", "key_file", "auth", "allow_unauthenticated", "source_id",
               "state_rate_hz", "heartbeat_rate_hz", "health_rate_hz", "clock", "resend_interval_s",
               "resend_timeout_s", "thread_priority", "receive_batch", "receive_buffer_bytes"});
  link::LinkConfig c;
  c.enabled = m.boolean_or("enabled", c.enabled);
  if (auto v = m.find("bind_address")) c.bind_address = ipv4(*v);
  if (auto v = m.find("bind_port")) c.bind_port = port(*v);
  if (auto v = m.find("peer_address")) c.peer_address = ipv4(*v);
  if (auto v = m.find("peer_port")) c.peer_port = port(*v);
  if (auto v = m.find("allowed_sources")) {
    for (const Value& e : v->list()) c.allowed_sources.push_back(ipv4(e));
  }
  if (auto v = m.find("key_file")) {
    std::filesystem::path p = v->string();
    if (p.is_relative()) p = std::filesystem::path(config_file).parent_path() / p;
    c.key_file = p.lexically_normal().string();
  }
  if (auto v = m.find("auth")) {
    const std::string a = v->string();
    if (a == "blake2b") {
      c.auth = wire::AuthAlgorithm::kBlake2b;
    } else if (a == "hmac-sha256") {
      c.auth = wire::AuthAlgorithm::kHmacSha256;
    } else {
      v->fail("must be blake2b or hmac-sha256, got '" + a + "'");
    }
  }
  c.allow_unauthenticated = m.boolean_or("allow_unauthenticated", c.allow_unauthenticated);
  if (auto v = m.find("source_id")) {
    const long long id = v->integer();
    if (id < 0 || id > 65535) v->fail("must be in [0, 65535]");
    c.source_id = static_cast<std::uint16_t>(id);
  }
  c.state_rate_hz = m.number_or("state_rate_hz", c.state_rate_hz, Bound::kPositive);
  if (c.state_rate_hz > 1000.0)
    m.fail_at("state_rate_hz", "must be at most the tick rate, 1000 Hz");
  c.heartbeat_rate_hz = m.number_or("heartbeat_rate_hz", c.heartbeat_rate_hz, Bound::kPositive);
  if (c.heartbeat_rate_hz < 1.0 || c.heartbeat_rate_hz > 100.0) {
    m.fail_at("heartbeat_rate_hz", "must be in [1, 100] Hz");
  }
  c.health_rate_hz = m.number_or("health_rate_hz", c.health_rate_hz, Bound::kPositive);
  if (m.has("clock")) {
    const MapReader clock =
        m.optional_map("clock", {"max_uncertainty_ms", "stale_after_s", "step_threshold_ms"});
    c.clock.max_uncertainty_ns = static_cast<std::int64_t>(
        1e6 * clock.number_or("max_uncertainty_ms",
                              1e-6 * static_cast<double>(c.clock.max_uncertainty_ns),
                              Bound::kPositive));
    c.clock.stale_after_ns = static_cast<std::int64_t>(
        1e9 * clock.number_or("stale_after_s", 1e-9 * static_cast<double>(c.clock.stale_after_ns),
                              Bound::kPositive));
    c.clock.step_threshold_ns = static_cast<std::int64_t>(
        1e6 * clock.number_or("step_threshold_ms",
                              1e-6 * static_cast<double>(c.clock.step_threshold_ns),
                              Bound::kPositive));
  }
  c.resend_interval_s = m.number_or("resend_interval_s", c.resend_interval_s, Bound::kPositive);
  c.resend_timeout_s = m.number_or("resend_timeout_s", c.resend_timeout_s, Bound::kPositive);
  if (c.resend_timeout_s < c.resend_interval_s) {
    m.fail_at("resend_timeout_s", "must be at least resend_interval_s");
  }
  if (auto v = m.find("thread_priority")) {
    const long long p = v->integer();
    if (p < 0 || p > 98)
      v->fail("must be a SCHED_FIFO priority in [1, 98] (below the tick's), or 0");
    c.thread_priority = static_cast<int>(p);
  }
  if (auto v = m.find("receive_batch")) {
    const long long b = v->integer();
    if (b < 1 || b > 64) v->fail("must be in [1, 64] datagrams");
    c.receive_batch = static_cast<int>(b);
  }
  if (auto v = m.find("receive_buffer_bytes")) {
    const long long b = v->integer();
    if (b < 65536 || b > (1LL << 30)) v->fail("must be in [65536, 2^30] bytes");
    c.receive_buffer_bytes = static_cast<int>(b);
  }
  if (c.enabled) {
    if (c.peer_address.empty()) m.fail_at("peer_address", "is required when the link is enabled");
    if (c.key_file.empty() && !c.allow_unauthenticated) {
      m.fail_at("key_file",
                "is required when the link is enabled: without a key anyone on the network can "
                "send corrections (set allow_unauthenticated: true only on an isolated bench)");
    }
  }
  return c;
}

}  // namespace legato::config::detail
