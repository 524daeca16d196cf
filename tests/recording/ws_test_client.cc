#include "tests/recording/ws_test_client.h"

#ifndef ASIO_STANDALONE
#define ASIO_STANDALONE
#endif
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

namespace actformer::recording::testing {
namespace {

using WsClient = websocketpp::client<websocketpp::config::asio_client>;
using Hdl = websocketpp::connection_hdl;

uint64_t get_le(const std::string& bytes, std::size_t at, int n) {
  uint64_t value = 0;
  for (int i = n - 1; i >= 0; --i) value = (value << 8) | static_cast<uint8_t>(bytes[at + i]);
  return value;
}

bool send_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::send(fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

bool eventually(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

std::optional<DataFrame> parse_data_frame(const std::string& bytes) {
  if (bytes.size() < 13 || static_cast<uint8_t>(bytes[0]) != 0x01) return std::nullopt;
  return DataFrame{static_cast<uint32_t>(get_le(bytes, 1, 4)), get_le(bytes, 5, 8), bytes.substr(13)};
}

// ---- WsTestClient ----

struct WsTestClient::State {
  WsClient client;
  std::thread thread;
  Hdl hdl;
  mutable std::mutex mu;
  std::condition_variable changed;
  enum { kConnecting, kOpen, kFailed, kClosed } phase = kConnecting;
  int http_status = 0;
  std::string subprotocol;
  std::deque<Message> inbox;

  void settle(Hdl h, decltype(phase) to) {
    websocketpp::lib::error_code ec;
    auto con = client.get_con_from_hdl(h, ec);
    std::lock_guard lock(mu);
    if (!ec) {
      http_status = con->get_response_code();
      subprotocol = con->get_response_header("Sec-WebSocket-Protocol");
    }
    phase = to;
    changed.notify_all();
  }
};

WsTestClient::WsTestClient() : state_(std::make_unique<State>()) {}

std::unique_ptr<WsTestClient> WsTestClient::connect(uint16_t port, const std::vector<std::string>& subprotocols) {
  std::unique_ptr<WsTestClient> self(new WsTestClient());
  State& s = *self->state_;
  s.client.clear_access_channels(websocketpp::log::alevel::all);
  s.client.clear_error_channels(websocketpp::log::elevel::all);
  s.client.init_asio();
  s.client.set_open_handler([&s](Hdl h) { s.settle(h, State::kOpen); });
  s.client.set_fail_handler([&s](Hdl h) { s.settle(h, State::kFailed); });
  s.client.set_close_handler([&s](Hdl) {
    std::lock_guard lock(s.mu);
    s.phase = State::kClosed;
    s.changed.notify_all();
  });
  s.client.set_message_handler([&s](Hdl, WsClient::message_ptr m) {
    std::lock_guard lock(s.mu);
    s.inbox.push_back({m->get_opcode() == websocketpp::frame::opcode::binary, m->get_payload()});
    s.changed.notify_all();
  });
  websocketpp::lib::error_code ec;
  auto con = s.client.get_connection("ws://127.0.0.1:" + std::to_string(port) + "/", ec);
  if (ec) return self;
  for (const std::string& p : subprotocols) con->add_subprotocol(p);
  s.hdl = con->get_handle();
  s.client.connect(con);
  s.thread = std::thread([&s] { s.client.run(); });
  std::unique_lock lock(s.mu);
  s.changed.wait_for(lock, 5s, [&s] { return s.phase != State::kConnecting; });
  return self;
}

WsTestClient::~WsTestClient() {
  State& s = *state_;
  asio::post(s.client.get_io_service(), [&s] {
    websocketpp::lib::error_code ec;
    s.client.close(s.hdl, websocketpp::close::status::normal, "bye", ec);
  });
  {
    std::unique_lock lock(s.mu);
    s.changed.wait_for(lock, 2s, [&s] { return s.phase != State::kOpen && s.phase != State::kConnecting; });
  }
  s.client.stop();
  if (s.thread.joinable()) s.thread.join();
}

bool WsTestClient::is_open() const {
  std::lock_guard lock(state_->mu);
  return state_->phase == State::kOpen;
}

bool WsTestClient::is_closed() const {
  std::lock_guard lock(state_->mu);
  return state_->phase == State::kClosed;
}

int WsTestClient::http_status() const {
  std::lock_guard lock(state_->mu);
  return state_->http_status;
}

std::string WsTestClient::subprotocol() const {
  std::lock_guard lock(state_->mu);
  return state_->subprotocol;
}

void WsTestClient::send_text(const std::string& text) {
  websocketpp::lib::error_code ec;
  state_->client.send(state_->hdl, text, websocketpp::frame::opcode::text, ec);
}

void WsTestClient::send_binary(const std::string& bytes) {
  websocketpp::lib::error_code ec;
  state_->client.send(state_->hdl, bytes, websocketpp::frame::opcode::binary, ec);
}

std::optional<WsTestClient::Message> WsTestClient::next(std::chrono::milliseconds timeout) {
  State& s = *state_;
  std::unique_lock lock(s.mu);
  if (!s.changed.wait_for(lock, timeout, [&s] { return !s.inbox.empty(); })) return std::nullopt;
  Message m = std::move(s.inbox.front());
  s.inbox.pop_front();
  return m;
}

std::optional<DataFrame> WsTestClient::next_frame(std::chrono::milliseconds timeout) {
  auto deadline = std::chrono::steady_clock::now() + timeout;
  while (auto m = next(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()))) {
    if (m->binary) return parse_data_frame(m->payload);
  }
  return std::nullopt;
}

std::optional<std::string> WsTestClient::next_text(std::chrono::milliseconds timeout) {
  auto deadline = std::chrono::steady_clock::now() + timeout;
  while (auto m = next(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()))) {
    if (!m->binary) return m->payload;
  }
  return std::nullopt;
}

// ---- StalledClient ----

std::unique_ptr<StalledClient> StalledClient::connect(uint16_t port) {
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return nullptr;
  std::unique_ptr<StalledClient> self(new StalledClient(fd));
  int small = 4096;  // set before connect, so the advertised window stays small
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return nullptr;
  std::string request = "GET / HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                        "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
                        "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n";
  if (!send_all(fd, request)) return nullptr;
  std::string response;  // byte by byte: nothing past the headers is read
  char c = 0;
  while (response.find("\r\n\r\n") == std::string::npos && response.size() < 4096 && ::recv(fd, &c, 1, 0) == 1) {
    response.push_back(c);
  }
  if (response.rfind("HTTP/1.1 101", 0) != 0) return nullptr;
  return self;
}

StalledClient::~StalledClient() { ::close(fd_); }

bool StalledClient::send_text(const std::string& text) {
  std::string frame;
  frame.push_back(static_cast<char>(0x81));  // FIN, text
  if (text.size() < 126) {
    frame.push_back(static_cast<char>(0x80 | text.size()));
  } else {
    frame.push_back(static_cast<char>(0x80 | 126));
    frame.push_back(static_cast<char>((text.size() >> 8) & 0xff));
    frame.push_back(static_cast<char>(text.size() & 0xff));
  }
  const char mask[4] = {0x12, 0x34, 0x56, 0x78};
  frame.append(mask, 4);
  for (std::size_t i = 0; i < text.size(); ++i) frame.push_back(static_cast<char>(text[i] ^ mask[i % 4]));
  return send_all(fd_, frame);
}

}  // namespace actformer::recording::testing
