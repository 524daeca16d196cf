#include "recording/foxglove_ws/foxglove_server.h"

#include <utility>

#include "common/core/idle_thread.h"
#include "recording/foxglove_ws/foxglove_server_impl.h"

namespace actformer::recording {

using namespace foxglove_detail;  // NOLINT: this layer's own
namespace fg = ws_protocol;

namespace {

bool is_known_encoding(std::string_view encoding) {
  for (std::string_view known : {"protobuf", "json", "flatbuffer", "cbor", "ros1", "cdr"}) {
    if (encoding == known) return true;
  }
  return false;
}

std::string new_session_id() {
  auto now = std::chrono::system_clock::now().time_since_epoch();
  return std::to_string(std::chrono::duration_cast<std::chrono::nanoseconds>(now).count());
}

}  // namespace

FoxgloveServer::Impl::Impl(FoxgloveServerOptions o) : options(std::move(o)), session_id(new_session_id()) {}

Status FoxgloveServer::Impl::listen() {
  if (options.queue_messages == 0) return Status::invalid_argument("foxglove server: queue_messages must be > 0");
  asio::error_code ec;
  asio::ip::address address = asio::ip::make_address(options.host, ec);
  if (ec) return Status::invalid_argument("foxglove server: host '" + options.host + "' is not an IP address");
  ws.clear_access_channels(websocketpp::log::alevel::all);
  ws.clear_error_channels(websocketpp::log::elevel::all);
  ws.init_asio(ec);
  if (ec) return Status::transport("foxglove server: " + ec.message());
  ws.set_reuse_addr(true);
  ws.set_max_message_size(kMaxClientMessageBytes);
  ws.set_close_handshake_timeout(kCloseHandshakeTimeoutMs);
  ws.set_validate_handler([this](Hdl h) { return on_validate(h); });
  ws.set_open_handler([this](Hdl h) { on_open(h); });
  ws.set_close_handler([this](Hdl h) { on_close(h); });
  ws.set_message_handler([this](Hdl h, WsServer::message_ptr m) { on_message(h, m); });
  std::string where = options.host + ":" + std::to_string(options.port);
  ws.listen(asio::ip::tcp::endpoint(address, options.port), ec);
  if (ec) return Status::transport("foxglove server: cannot listen on " + where + ": " + ec.message());
  bound_port = ws.get_local_endpoint(ec).port();
  if (!ec) ws.start_accept(ec);
  if (ec) return Status::transport("foxglove server: cannot accept on " + where + ": " + ec.message());
  pump_timer = std::make_unique<asio::steady_timer>(ws.get_io_service());
  close_deadline = std::make_unique<asio::steady_timer>(ws.get_io_service());
  arm_pump_timer();
  return Status::ok();
}

void FoxgloveServer::Impl::run() {
  // Viewers get the CPU the run leaves; a starved sender only fills its
  // clients' drop-oldest queues.
  run_this_thread_when_idle();
  // A handler that throws (bad_alloc, a websocketpp surprise) must not take
  // the process down: go on serving.
  for (;;) {
    try {
      ws.run();
      return;
    } catch (const std::exception&) {
      std::lock_guard lock(mu);
      ++handler_exceptions;
    }
  }
}

void FoxgloveServer::Impl::shutdown() {
  asio::post(ws.get_io_service(), [this] { begin_shutdown(); });
  if (thread.joinable()) thread.join();
}

void FoxgloveServer::Impl::begin_shutdown() {
  stopping = true;
  pump_timer->cancel();
  websocketpp::lib::error_code ec;
  ws.stop_listening(ec);
  std::vector<ConnectionPtr> open;
  {
    std::lock_guard lock(mu);
    for (auto& [hdl, client] : clients) open.push_back(client->connection);
  }
  if (open.empty()) return ws.stop();
  for (const ConnectionPtr& c : open) c->close(websocketpp::close::status::going_away, "server shutting down", ec);
  close_deadline->expires_after(kCloseGrace);
  close_deadline->async_wait([this](const asio::error_code& e) {
    if (!e) ws.stop();
  });
}

// ---- FoxgloveServer ----

Result<std::unique_ptr<FoxgloveServer>> FoxgloveServer::start(FoxgloveServerOptions options) {
  auto impl = std::make_unique<Impl>(std::move(options));
  try {
    Status listening = impl->listen();
    if (!listening.is_ok()) return listening;
  } catch (const std::exception& e) {
    return Status::transport(std::string("foxglove server: ") + e.what());
  }
  Impl* raw = impl.get();
  raw->thread = std::thread([raw] { raw->run(); });
  return std::unique_ptr<FoxgloveServer>(new FoxgloveServer(std::move(impl)));
}

FoxgloveServer::FoxgloveServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

FoxgloveServer::~FoxgloveServer() { impl_->shutdown(); }

uint16_t FoxgloveServer::port() const { return impl_->bound_port; }

Result<uint16_t> FoxgloveServer::add_channel(const Channel& channel) {
  if (channel.topic.empty()) return Status::invalid_argument("foxglove server: a channel needs a topic");
  if (!is_known_encoding(channel.message_encoding)) {
    return Status::invalid_argument("foxglove server: unknown message encoding '" + channel.message_encoding +
                                    "' on " + channel.topic);
  }
  Impl& s = *impl_;
  fg::AdvertisedChannel advertised{0, channel.topic, channel.message_encoding, channel.schema.name,
                                   fg::schema_for_wire(channel.schema.encoding, channel.schema.data),
                                   channel.schema.encoding};
  std::vector<ConnectionPtr> told;
  {
    std::lock_guard lock(s.mu);
    for (const auto& c : s.channels) {
      if (c.topic == channel.topic) return Status::invalid_argument("foxglove server: topic " + channel.topic + " added twice");
    }
    if (s.channels.size() >= 0xffff) return Status::invalid_argument("foxglove server: out of channel ids");
    advertised.id = static_cast<uint16_t>(s.channels.size() + 1);
    s.channels.push_back(advertised);
    for (auto& [hdl, client] : s.clients) told.push_back(client->connection);
  }
  if (!told.empty()) {
    std::string text = fg::advertise_json({advertised});
    asio::post(s.ws.get_io_service(), [impl = impl_.get(), told = std::move(told), text = std::move(text)] {
      for (const ConnectionPtr& c : told) impl->send_text(c, text);
    });
  }
  return advertised.id;
}

Status FoxgloveServer::write(uint16_t channel_id, uint64_t log_time_ns, std::string_view payload) {
  Impl& s = *impl_;
  bool queued = false;
  {
    std::lock_guard lock(s.mu);
    if (channel_id == 0 || channel_id > s.channels.size()) {
      return Status::not_found("foxglove server: no channel " + std::to_string(channel_id));
    }
    for (auto& [hdl, client] : s.clients) {
      uint64_t dropped_before = client->session.dropped();
      if (!client->session.enqueue(channel_id, log_time_ns, payload)) continue;
      queued = true;
      s.total_dropped += client->session.dropped() - dropped_before;
    }
  }
  if (queued) s.post_pump();
  return Status::ok();
}

bool FoxgloveServer::wants(uint16_t channel_id) const {
  const Impl& s = *impl_;
  std::lock_guard lock(s.mu);
  for (const auto& [hdl, client] : s.clients) {
    if (client->session.subscribes(channel_id)) return true;
  }
  return false;
}

FoxgloveServerCounters FoxgloveServer::counters() const {
  const Impl& s = *impl_;
  std::lock_guard lock(s.mu);
  FoxgloveServerCounters out;
  out.clients_connected = s.clients.size();
  out.messages_sent = s.total_sent;
  out.messages_dropped = s.total_dropped;
  out.protocol_errors = s.total_protocol_errors;
  out.handshakes_refused = s.handshakes_refused;
  out.handler_exceptions = s.handler_exceptions;
  for (const auto& [hdl, client] : s.clients) {
    const ClientSession& c = client->session;
    out.clients.push_back({c.id(), c.remote(), c.subscriptions(), c.queued(), c.sent(), c.dropped(), c.protocol_errors()});
  }
  return out;
}

}  // namespace actformer::recording
