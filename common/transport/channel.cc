#include "common/transport/channel.h"

#include <arpa/inet.h>
#include <google/protobuf/io/coded_stream.h>

#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <utility>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "common/logging/log.h"

namespace copo::transport {
namespace {

constexpr const char* kZapEndpoint = "inproc://zeromq.zap.01";  // fixed by RFC 27
constexpr std::size_t kZ85KeyChars = 40;

bool IsZ85Key(const std::string& key) {
  if (key.size() != kZ85KeyChars) return false;
  uint8_t raw[32];
  return zmq_z85_decode(raw, key.c_str()) != nullptr;
}

int ZmqType(SocketKind kind) {
  switch (kind) {
    case SocketKind::kPush:
      return ZMQ_PUSH;
    case SocketKind::kPull:
      return ZMQ_PULL;
    case SocketKind::kPub:
      return ZMQ_PUB;
    case SocketKind::kSub:
      return ZMQ_SUB;
    case SocketKind::kRouter:
      return ZMQ_ROUTER;
    case SocketKind::kDealer:
      return ZMQ_DEALER;
  }
  return ZMQ_PAIR;
}

bool CanSend(SocketKind kind) { return kind != SocketKind::kPull && kind != SocketKind::kSub; }
bool CanReceive(SocketKind kind) { return kind != SocketKind::kPush && kind != SocketKind::kPub; }

std::string ToString(const zmq::message_t& m) {
  return std::string(static_cast<const char*>(m.data()), m.size());
}

}  // namespace

const char* SocketKindName(SocketKind kind) {
  switch (kind) {
    case SocketKind::kPush:
      return "PUSH";
    case SocketKind::kPull:
      return "PULL";
    case SocketKind::kPub:
      return "PUB";
    case SocketKind::kSub:
      return "SUB";
    case SocketKind::kRouter:
      return "ROUTER";
    case SocketKind::kDealer:
      return "DEALER";
  }
  return "?";
}

bool IsLoopbackEndpoint(const std::string& endpoint) {
  if (endpoint.rfind("inproc://", 0) == 0 || endpoint.rfind("ipc://", 0) == 0) return true;
  const std::string tcp = "tcp://";
  if (endpoint.rfind(tcp, 0) != 0) return false;  // pgm, ws, ...: never loopback-only
  const std::string rest = endpoint.substr(tcp.size());
  if (!rest.empty() && rest[0] == '[') {
    const std::size_t close = rest.find(']');
    if (close == std::string::npos || close + 1 >= rest.size() || rest[close + 1] != ':') {
      return false;
    }
    in6_addr a6{};
    return inet_pton(AF_INET6, rest.substr(1, close - 1).c_str(), &a6) == 1 &&
           std::memcmp(&a6, &in6addr_loopback, sizeof a6) == 0;
  }
  const std::size_t colon = rest.rfind(':');
  if (colon == std::string::npos) return false;
  const std::string host = rest.substr(0, colon);
  if (host == "localhost") return true;
  // Only a literal dotted quad counts: a host name such as "127.example.com" may resolve
  // anywhere.
  in_addr a4{};
  if (inet_pton(AF_INET, host.c_str(), &a4) != 1) return false;
  return (ntohl(a4.s_addr) >> 24) == 127;
}

// ---------------------------------------------------------------------------------------
// Context

struct Context::Impl {
  zmq::context_t ctx;

  std::mutex mu;                      // guards channels and the ZAP start / stop
  std::set<Channel::Impl*> channels;  // alive, so the destructor can close their sockets
  std::thread zap_thread;
  zmq::socket_t zap_stop;  // our end of the PAIR that tells the ZAP thread to quit
  int next_domain = 0;

  // ZAP domain -> the client keys it lets in. Read by the ZAP
  // thread, written by Bind / ~Channel.
  std::mutex domains_mu;
  struct Clients {
    std::set<std::string> keys;
    bool any = false;  // every CURVE client, said explicitly (allow_any_client)
  };
  std::map<std::string, Clients> domains;
  logging::Throttle refusals_logged;  // the ZAP thread's alone
  int64_t refusals = 0;

  StatusOr<std::string> RegisterServer(const std::vector<std::string>& keys, bool any);
  void UnregisterServer(const std::string& domain);
  void StopZap();
  void ZapLoop(zmq::socket_t rep, zmq::socket_t stop);
  void AnswerZap(zmq::socket_t& rep);
};

StatusOr<std::string> Context::Impl::RegisterServer(const std::vector<std::string>& keys,
                                                    bool any) {
  std::lock_guard<std::mutex> lock(mu);
  if (!zap_thread.joinable()) {
    // The handler must be bound before the first CURVE server socket binds: without one,
    // libzmq lets every CURVE client in.
    try {
      zmq::socket_t rep(ctx, zmq::socket_type::rep);
      rep.set(zmq::sockopt::linger, 0);
      rep.bind(kZapEndpoint);
      const std::string stop_endpoint =
          "inproc://copo-zap-stop-" + std::to_string(reinterpret_cast<uintptr_t>(this));
      zmq::socket_t stop_far(ctx, zmq::socket_type::pair);
      stop_far.set(zmq::sockopt::linger, 0);
      stop_far.bind(stop_endpoint);
      zap_stop = zmq::socket_t(ctx, zmq::socket_type::pair);
      zap_stop.set(zmq::sockopt::linger, 0);
      zap_stop.connect(stop_endpoint);
      // Sockets may move to another thread; std::thread's start is the memory barrier.
      zap_thread = std::thread(&Impl::ZapLoop, this, std::move(rep), std::move(stop_far));
    } catch (const zmq::error_t& e) {
      zap_stop.close();
      return Status::IoError(std::string("cannot start the CURVE authentication handler: ") +
                             e.what());
    }
  }
  std::string domain = "copo-" + std::to_string(next_domain++);
  std::lock_guard<std::mutex> dlock(domains_mu);
  domains[domain] = Clients{std::set<std::string>(keys.begin(), keys.end()), any};
  return domain;
}

void Context::Impl::UnregisterServer(const std::string& domain) {
  std::lock_guard<std::mutex> dlock(domains_mu);
  domains.erase(domain);
}

void Context::Impl::StopZap() {
  std::lock_guard<std::mutex> lock(mu);
  if (!zap_thread.joinable()) return;
  try {
    (void)zap_stop.send(zmq::str_buffer("stop"), zmq::send_flags::dontwait);
  } catch (const zmq::error_t&) {
    // The thread is gone already; join below returns at once.
  }
  zap_thread.join();
  zap_stop.close();
}

void Context::Impl::ZapLoop(zmq::socket_t rep, zmq::socket_t stop) {
  try {
    zmq::pollitem_t items[] = {{rep.handle(), 0, ZMQ_POLLIN, 0}, {stop.handle(), 0, ZMQ_POLLIN, 0}};
    for (;;) {
      try {
        zmq::poll(items, 2, std::chrono::milliseconds{-1});
      } catch (const zmq::error_t& e) {
        if (e.num() == EINTR) continue;
        throw;
      }
      if (items[1].revents & ZMQ_POLLIN) break;
      if (items[0].revents & ZMQ_POLLIN) AnswerZap(rep);
    }
  } catch (const std::exception& e) {
    // Without a handler, pending CURVE handshakes fail rather than pass: the server
    // sockets still wait for a ZAP reply.
    logging::Error("copo transport: CURVE authentication handler stopped: %s", e.what());
  }
}

// RFC 27: request = version, request id, domain, address, identity, mechanism,
// credentials...; reply = version, request id, status code, status text, user id, metadata.
void Context::Impl::AnswerZap(zmq::socket_t& rep) {
  std::vector<zmq::message_t> req;
  if (!zmq::recv_multipart(rep, std::back_inserter(req), zmq::recv_flags::dontwait)) return;
  std::string request_id = req.size() > 1 ? ToString(req[1]) : std::string();
  std::string code = "400", text, user;
  if (req.size() < 6 || ToString(req[0]) != "1.0") {
    code = "500";
    text = "malformed ZAP request";
  } else {
    const std::string domain = ToString(req[2]);
    const std::string mechanism = ToString(req[5]);
    std::lock_guard<std::mutex> dlock(domains_mu);
    auto it = domains.find(domain);
    if (mechanism == "CURVE") {
      if (it == domains.end()) {
        text = "unknown ZAP domain";
      } else if (req.size() != 7 || req[6].size() != 32) {
        text = "malformed CURVE credentials";
      } else {
        char z85[kZ85KeyChars + 1];
        zmq_z85_encode(z85, static_cast<const uint8_t*>(req[6].data()), 32);
        user = z85;
        if (it->second.any || it->second.keys.count(user)) {
          code = "200";
          text = "OK";
        } else if (it->second.keys.empty()) {
          // An empty list is a folder nobody filled, not a decision to let everyone in.
          text = "no client key is authorised";
        } else {
          text = "client key not authorised";
        }
      }
    } else if (mechanism == "NULL" && it == domains.end()) {
      // Plain loopback sockets carry no credentials by design.
      code = "200";
      text = "OK";
    } else {
      text = "mechanism " + mechanism + " not accepted";
    }
  }
  if (code != "200") {
    // Who knocked and why not: an operator's first clue to a worker with the wrong keys.
    ++refusals;
    if (refusals_logged.Pass())
      logging::Warn("copo transport: refused a client from %s (%s%s%s); %lld refusal(s) so far",
                    req.size() > 3 ? ToString(req[3]).c_str() : "?", text.c_str(),
                    user.empty() ? "" : ", key ", user.substr(0, 8).c_str(),
                    static_cast<long long>(refusals));
  }
  std::vector<zmq::message_t> reply;
  reply.emplace_back(std::string("1.0"));
  reply.emplace_back(request_id);
  reply.emplace_back(code);
  reply.emplace_back(text);
  reply.emplace_back(user);
  reply.emplace_back();
  zmq::send_multipart(rep, reply, zmq::send_flags::dontwait);
}

// ---------------------------------------------------------------------------------------
// Channel

struct Channel::Impl {
  Context::Impl* ctx = nullptr;  // null once the Context is gone
  zmq::socket_t socket;
  SocketKind kind = SocketKind::kPush;
  std::string endpoint;
  ChannelOptions options;
  std::string zap_domain;  // set for CURVE servers
  std::atomic<int64_t> dropped{0};
  std::string last_drop_reason;
  logging::Throttle drops_logged;
};

Context::Context() : impl_(std::make_unique<Impl>()) {}

Context::~Context() {
  // Order matters: the ZAP thread first (it owns sockets of this context), then every
  // socket still open, so that terminating the context cannot block.
  impl_->StopZap();
  {
    std::lock_guard<std::mutex> lock(impl_->mu);
    for (Channel::Impl* ch : impl_->channels) {
      ch->socket.close();
      ch->ctx = nullptr;
    }
    impl_->channels.clear();
  }
  impl_->ctx.close();
}

Channel::Channel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Channel::~Channel() {
  if (impl_->ctx != nullptr) {
    Context::Impl* ctx = impl_->ctx;
    if (!impl_->zap_domain.empty()) ctx->UnregisterServer(impl_->zap_domain);
    std::lock_guard<std::mutex> lock(ctx->mu);
    ctx->channels.erase(impl_.get());
    impl_->socket.close();
  }
}

StatusOr<std::unique_ptr<Channel>> Channel::Bind(Context& ctx, SocketKind kind,
                                                 const std::string& endpoint,
                                                 const Security& security,
                                                 const ChannelOptions& options) {
  return Open(ctx, kind, endpoint, security, options, /*bind=*/true);
}

StatusOr<std::unique_ptr<Channel>> Channel::Connect(Context& ctx, SocketKind kind,
                                                    const std::string& endpoint,
                                                    const Security& security,
                                                    const ChannelOptions& options) {
  return Open(ctx, kind, endpoint, security, options, /*bind=*/false);
}

StatusOr<std::unique_ptr<Channel>> Channel::Open(Context& ctx, SocketKind kind,
                                                 const std::string& endpoint,
                                                 const Security& security,
                                                 const ChannelOptions& options, bool bind) {
  if (bind && !security.curve && !IsLoopbackEndpoint(endpoint)) {
    return Status::Invalid("binding " + endpoint +
                           " beyond loopback needs CURVE keys (make them with `copo keygen`)");
  }
  const bool curve_server = security.curve && security.server_public_key.empty();
  if (security.curve) {
    if (!IsZ85Key(security.secret_key)) {
      return Status::Invalid("CURVE secret key is not a 40-character Z85 key");
    }
    if (!curve_server) {
      if (!IsZ85Key(security.server_public_key)) {
        return Status::Invalid("CURVE server public key is not a 40-character Z85 key");
      }
      if (!IsZ85Key(security.public_key)) {
        return Status::Invalid("CURVE public key is not a 40-character Z85 key");
      }
    }
    for (const std::string& k : security.authorised_clients) {
      if (!IsZ85Key(k)) {
        return Status::Invalid("authorised client key '" + k + "' is not a 40-character Z85 key");
      }
    }
  }
  if (options.max_frame_bytes == 0) return Status::Invalid("max_frame_bytes must be > 0");

  // libzmq binds to addresses and interface names, not host names: "localhost" would be
  // looked up as an interface and fail.
  std::string target = endpoint;
  const std::string localhost = "tcp://localhost:";
  if (bind && target.rfind(localhost, 0) == 0) {
    target = "tcp://127.0.0.1:" + target.substr(localhost.size());
  }

  auto impl = std::make_unique<Impl>();
  impl->kind = kind;
  impl->options = options;
  impl->endpoint = target;
  const char* verb = bind ? "bind" : "connect to";
  try {
    impl->socket = zmq::socket_t(ctx.impl_->ctx, ZmqType(kind));
    zmq::socket_t& s = impl->socket;
    s.set(zmq::sockopt::linger, options.linger_ms);
    s.set(zmq::sockopt::sndhwm, options.high_water_mark);
    s.set(zmq::sockopt::rcvhwm, options.high_water_mark);
    s.set(zmq::sockopt::sndtimeo, options.send_timeout_ms);
    // libzmq speaks IPv6 only when asked; a bracketed address is the asking.
    if (endpoint.find('[') != std::string::npos) s.set(zmq::sockopt::ipv6, true);
    if (kind == SocketKind::kSub) s.set(zmq::sockopt::subscribe, "");
    // libzmq drops the connection of a peer whose frame is too large before buffering it,
    // so a 600 MB frame costs no memory; Receive's own check stays for the frames below.
    s.set(zmq::sockopt::maxmsgsize, static_cast<int64_t>(options.max_frame_bytes));
    // An unknown peer is an error to report, not a message to lose silently.
    if (kind == SocketKind::kRouter) s.set(zmq::sockopt::router_mandatory, true);
    if (curve_server) {
      StatusOr<std::string> domain =
          ctx.impl_->RegisterServer(security.authorised_clients, security.allow_any_client);
      if (!domain.ok()) return domain.status();
      impl->zap_domain = domain.value();
      s.set(zmq::sockopt::zap_domain, impl->zap_domain);
      s.set(zmq::sockopt::curve_server, true);
      s.set(zmq::sockopt::curve_secretkey, security.secret_key);
    } else if (security.curve) {
      s.set(zmq::sockopt::curve_serverkey, security.server_public_key);
      s.set(zmq::sockopt::curve_publickey, security.public_key);
      s.set(zmq::sockopt::curve_secretkey, security.secret_key);
    }
    if (bind) {
      s.bind(target);
      impl->endpoint = s.get(zmq::sockopt::last_endpoint);
    } else {
      s.connect(target);
    }
  } catch (const zmq::error_t& e) {
    if (!impl->zap_domain.empty()) ctx.impl_->UnregisterServer(impl->zap_domain);
    impl->socket.close();
    return Status::IoError(std::string("cannot ") + verb + " " + endpoint + " (" +
                           SocketKindName(kind) + "): " + e.what());
  }
  impl->ctx = ctx.impl_.get();
  {
    std::lock_guard<std::mutex> lock(ctx.impl_->mu);
    ctx.impl_->channels.insert(impl.get());
  }
  return std::unique_ptr<Channel>(new Channel(std::move(impl)));
}

const std::string& Channel::endpoint() const { return impl_->endpoint; }
SocketKind Channel::kind() const { return impl_->kind; }
int64_t Channel::dropped() const { return impl_->dropped.load(std::memory_order_relaxed); }
const std::string& Channel::last_drop_reason() const { return impl_->last_drop_reason; }

void Channel::set_send_timeout_ms(int ms) {
  impl_->options.send_timeout_ms = ms;
  if (impl_->ctx == nullptr) return;
  try {
    impl_->socket.set(zmq::sockopt::sndtimeo, ms);
  } catch (const zmq::error_t&) {
    // Only fails on a closed socket, which Send reports.
  }
}

Status Channel::Send(const proto::Envelope& envelope) {
  if (impl_->kind == SocketKind::kRouter) {
    return Status::Invalid("a ROUTER channel sends with SendTo(peer, envelope)");
  }
  return SendFrames(nullptr, envelope);
}

Status Channel::SendTo(const std::string& peer, const proto::Envelope& envelope) {
  if (impl_->kind != SocketKind::kRouter) {
    return Status::Invalid(std::string("SendTo needs a ROUTER channel, not ") +
                           SocketKindName(impl_->kind));
  }
  return SendFrames(&peer, envelope);
}

Status Channel::SendFrames(const std::string* peer, const proto::Envelope& envelope) {
  using google::protobuf::io::CodedOutputStream;
  if (!CanSend(impl_->kind)) {
    return Status::Invalid(std::string("cannot send on a ") + SocketKindName(impl_->kind) +
                           " channel");
  }
  if (impl_->ctx == nullptr) return Status::IoError("channel closed: its Context is gone");
  if (envelope.body_case() == proto::Envelope::BODY_NOT_SET) {
    return Status::Invalid("refusing to send an Envelope with no body");
  }
  // Rather than copy a possibly large Envelope to set its version, put the field in front:
  // protobuf takes fields in any order.
  const uint32_t version = proto::Schema::CURRENT;
  const std::size_t prefix =
      envelope.has_schema_version()
          ? 0
          : 1 + CodedOutputStream::VarintSize32(version);  // tag of field 1 is one byte
  const std::size_t body = envelope.ByteSizeLong();
  const std::size_t total = prefix + body;
  if (total > impl_->options.max_frame_bytes || body > static_cast<std::size_t>(INT_MAX)) {
    return Status::Invalid("Envelope of " + std::to_string(total) +
                           " bytes exceeds the frame limit of " +
                           std::to_string(impl_->options.max_frame_bytes) + " bytes");
  }
  try {
    zmq::message_t msg(total);
    auto* data = static_cast<uint8_t*>(msg.data());
    if (prefix > 0) {
      data[0] = 0x08;  // field 1, varint
      CodedOutputStream::WriteVarint32ToArray(version, data + 1);
    }
    if (!envelope.SerializeToArray(data + prefix, static_cast<int>(body))) {
      return Status::Invalid("Envelope does not serialise");
    }
    const int timeout = impl_->options.send_timeout_ms;
    if (peer != nullptr) {
      if (!impl_->socket.send(zmq::buffer(*peer), zmq::send_flags::sndmore)) {
        return Status::IoError("send to a peer on " + impl_->endpoint + " timed out after " +
                               std::to_string(timeout) + " ms");
      }
    }
    if (!impl_->socket.send(msg, zmq::send_flags::none)) {
      return Status::IoError(std::string("send on ") + SocketKindName(impl_->kind) + " " +
                             impl_->endpoint + " timed out after " + std::to_string(timeout) +
                             " ms (no peer, or its queue is full)");
    }
  } catch (const zmq::error_t& e) {
    if (e.num() == EHOSTUNREACH) {
      return Status::NotFound("no peer with that identity is connected to " + impl_->endpoint);
    }
    return Status::IoError("send on " + impl_->endpoint + " failed: " + e.what());
  }
  return Status::Ok();
}

Received Channel::Drop(std::string reason) {
  const int64_t n = impl_->dropped.fetch_add(1, std::memory_order_relaxed) + 1;
  impl_->last_drop_reason = std::move(reason);
  // The first few, then one line now and then with the count: a flood must not flood the
  // log too.
  if (impl_->drops_logged.Pass())
    logging::Warn("copo transport: dropped a frame on %s %s: %s (%lld dropped so far)",
                  SocketKindName(impl_->kind), impl_->endpoint.c_str(),
                  impl_->last_drop_reason.c_str(), static_cast<long long>(n));
  return Received::kDropped;
}

Received Channel::Receive(proto::Envelope* out, int timeout_ms, std::string* peer) {
  assert(CanReceive(impl_->kind) && "Receive on a send-only channel");
  if (peer != nullptr) peer->clear();
  if (!CanReceive(impl_->kind) || impl_->ctx == nullptr) return Received::kTimeout;
  const bool routed = impl_->kind == SocketKind::kRouter;
  const std::size_t expected_parts = routed ? 2 : 1;
  zmq::message_t identity, body;
  std::size_t parts = 0;
  try {
    zmq::pollitem_t item{impl_->socket.handle(), 0, ZMQ_POLLIN, 0};
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    zmq::message_t part;
    // POLLIN can be set with nothing to read (ZeroMQ's edge-triggered signalling), so
    // look again until the deadline rather than report an early timeout.
    for (;;) {
      long wait = -1;
      if (timeout_ms >= 0) {
        wait = std::max<long>(0, std::chrono::duration_cast<std::chrono::milliseconds>(
                                     deadline - std::chrono::steady_clock::now())
                                     .count());
      }
      if (zmq::poll(&item, 1, std::chrono::milliseconds{wait}) == 0) return Received::kTimeout;
      if (impl_->socket.recv(part, zmq::recv_flags::dontwait)) break;
      if (wait == 0) return Received::kTimeout;
    }
    // All parts of a message arrive together, so draining with dontwait is safe; only the
    // frames we may use are kept.
    for (;;) {
      const bool more = part.more();
      ++parts;
      if (routed && parts == 1) {
        identity = std::move(part);
      } else if (parts == expected_parts) {
        body = std::move(part);
      }
      if (!more || !impl_->socket.recv(part, zmq::recv_flags::dontwait)) break;
    }
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR || e.num() == ETERM) return Received::kTimeout;
    if (parts == 0) return Received::kTimeout;
    return Drop(std::string("receive failed: ") + e.what());
  } catch (const std::exception& e) {  // e.g. bad_alloc: report, never escape
    return Drop(std::string("receive failed: ") + e.what());
  }
  out->Clear();
  if (parts != expected_parts) {
    return Drop("unexpected " + std::to_string(parts) + "-part message (expected " +
                std::to_string(expected_parts) + ")");
  }
  const std::size_t size = body.size();
  if (size > impl_->options.max_frame_bytes || size > static_cast<std::size_t>(INT_MAX)) {
    return Drop("frame of " + std::to_string(size) + " bytes exceeds the limit of " +
                std::to_string(impl_->options.max_frame_bytes) + " bytes");
  }
  if (!out->ParseFromArray(body.data(), static_cast<int>(size))) {
    out->Clear();
    return Drop("frame of " + std::to_string(size) + " bytes is not an Envelope");
  }
  if (!out->has_schema_version() || out->schema_version() != proto::Schema::CURRENT) {
    const std::string got =
        out->has_schema_version() ? std::to_string(out->schema_version()) : "none";
    out->Clear();
    return Drop("schema version " + got + " (this build speaks " +
                std::to_string(proto::Schema::CURRENT) + ")");
  }
  if (out->body_case() == proto::Envelope::BODY_NOT_SET) {
    out->Clear();
    return Drop("Envelope has no body");
  }
  if (peer != nullptr && routed) *peer = ToString(identity);
  return Received::kMessage;
}

}  // namespace copo::transport
