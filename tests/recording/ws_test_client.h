#pragma once
// WebSocket clients for the Foxglove server's tests: a websocketpp client
// that keeps every message it receives, and a raw TCP client that does
// the handshake and then never reads again (a stalled viewer).
//
// Built as C++17 like everything that includes websocketpp 0.8.2.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace actformer::recording::testing {

using namespace std::chrono_literals;

// Polls `condition` every few milliseconds until it holds or `timeout` passes.
bool eventually(const std::function<bool()>& condition, std::chrono::milliseconds timeout = 10s);

// A Message Data frame taken apart; nothing when `bytes` is not one.
struct DataFrame {
  uint32_t subscription_id = 0;
  uint64_t log_time_ns = 0;
  std::string payload;
};
std::optional<DataFrame> parse_data_frame(const std::string& bytes);

class WsTestClient {
 public:
  struct Message {
    bool binary = false;
    std::string payload;
  };

  // Connects to ws://127.0.0.1:<port>/ offering `subprotocols`, and waits
  // (up to 5 s) until the handshake succeeded or failed.
  static std::unique_ptr<WsTestClient> connect(uint16_t port, const std::vector<std::string>& subprotocols);
  ~WsTestClient();

  bool is_open() const;
  bool is_closed() const;   // opened, then closed (by either side)
  int http_status() const;  // the handshake's HTTP status (101 when accepted)
  std::string subprotocol() const;  // as the server's handshake response names it

  void send_text(const std::string& text);
  void send_binary(const std::string& bytes);

  // The next message not yet taken, waiting up to `timeout`.
  std::optional<Message> next(std::chrono::milliseconds timeout = 5s);
  // The next binary message (text ones before it are skipped).
  std::optional<DataFrame> next_frame(std::chrono::milliseconds timeout = 5s);
  // The next text message (binary ones before it are skipped).
  std::optional<std::string> next_text(std::chrono::milliseconds timeout = 5s);

  struct State;

 private:
  WsTestClient();
  std::unique_ptr<State> state_;
};

// A TCP client with a tiny receive buffer that performs the WebSocket
// handshake (offering foxglove.websocket.v1), sends what it is told and
// reads nothing after the handshake's response.
class StalledClient {
 public:
  static std::unique_ptr<StalledClient> connect(uint16_t port);
  ~StalledClient();
  // Sends one masked text frame; false on a socket error.
  bool send_text(const std::string& text);

 private:
  explicit StalledClient(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace actformer::recording::testing
