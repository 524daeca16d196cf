#pragma once
// FoxgloveServer's insides, shared by foxglove_server.cpp (start, stop and
// the run's side: add_channel, write, counters) and foxglove_server_io.cpp
// (the server's thread: handshakes, client requests, sending). Private to
// this layer: it includes websocketpp, so it is compiled as C++17 (GCC 12
// rejects websocketpp 0.8.2's constructors in C++20).
//
// Threads: `mu` guards the channels, the clients and the counters; a
// Client's connection and `stopping` are touched on the server's thread
// only; websocketpp is never called with `mu` held (a failing send may
// call on_close, which takes it).

// websocketpp over standalone Asio (no Boost).
#ifndef ASIO_STANDALONE
#define ASIO_STANDALONE
#endif
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "recording/foxglove_ws/client_session.h"
#include "recording/foxglove_ws/foxglove_protocol.h"
#include "recording/foxglove_ws/foxglove_server.h"

namespace actformer::recording {
namespace foxglove_detail {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
using ConnectionPtr = WsServer::connection_ptr;

inline constexpr std::size_t kMaxClientMessageBytes = 64 * 1024;
inline constexpr std::size_t kMaxClients = 64;
// Frames are handed to a connection only while its send queue holds less.
inline constexpr std::size_t kMaxHandedBytes = 256 * 1024;
// Status replies to a client whose send queue holds more are skipped.
inline constexpr std::size_t kMaxControlBacklogBytes = 1024 * 1024;
inline constexpr auto kPumpPeriod = std::chrono::milliseconds(10);
inline constexpr auto kCloseGrace = std::chrono::seconds(1);
inline constexpr long kCloseHandshakeTimeoutMs = 800;

// A connection with the session it carries; the connection is touched on
// the server's thread only.
struct Client {
  ConnectionPtr connection;
  ClientSession session;
};

}  // namespace foxglove_detail

struct FoxgloveServer::Impl {
  using Hdl = foxglove_detail::Hdl;
  using WsServer = foxglove_detail::WsServer;
  using ConnectionPtr = foxglove_detail::ConnectionPtr;
  using Client = foxglove_detail::Client;

  explicit Impl(FoxgloveServerOptions o);

  Status listen();
  void run();
  void shutdown();

  // The server's thread.
  bool on_validate(Hdl hdl);
  void on_open(Hdl hdl);
  void on_close(Hdl hdl);
  void on_message(Hdl hdl, const WsServer::message_ptr& message);
  void answer(const std::shared_ptr<Client>& client, const std::optional<ws_protocol::RequestError>& error);
  void send_text(const ConnectionPtr& connection, const std::string& text);
  void pump_all();
  void pump(Client& client);
  void arm_pump_timer();
  void begin_shutdown();
  void post_pump();

  std::shared_ptr<Client> find(Hdl hdl);

  FoxgloveServerOptions options;
  std::string session_id;
  WsServer ws;
  std::unique_ptr<asio::steady_timer> pump_timer;
  std::unique_ptr<asio::steady_timer> close_deadline;
  std::thread thread;
  uint16_t bound_port = 0;
  std::atomic<bool> pump_posted{false};
  bool stopping = false;  // the server's thread only

  mutable std::mutex mu;  // guards everything below
  std::vector<ws_protocol::AdvertisedChannel> channels;  // channel id - 1
  std::map<Hdl, std::shared_ptr<Client>, std::owner_less<Hdl>> clients;
  uint64_t next_client_id = 1;
  uint64_t total_sent = 0;
  uint64_t total_dropped = 0;
  uint64_t total_protocol_errors = 0;
  uint64_t handshakes_refused = 0;
  uint64_t handler_exceptions = 0;
};

}  // namespace actformer::recording
