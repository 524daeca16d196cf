// The server's thread: handshakes, what a client is sent on opening, its
// requests, and moving queued frames onto connections that can take them.
#include "recording/foxglove_ws/foxglove_server_impl.h"

namespace actformer::recording {

using namespace foxglove_detail;  // NOLINT: this layer's own
namespace fg = ws_protocol;

std::shared_ptr<Client> FoxgloveServer::Impl::find(Hdl hdl) {
  std::lock_guard lock(mu);
  auto it = clients.find(hdl);
  return it == clients.end() ? nullptr : it->second;
}

bool FoxgloveServer::Impl::on_validate(Hdl hdl) {
  websocketpp::lib::error_code ec;
  ConnectionPtr connection = ws.get_con_from_hdl(hdl, ec);
  if (ec || stopping) return false;
  if (std::lock_guard lock(mu); clients.size() >= kMaxClients) {
    ++handshakes_refused;
    connection->set_status(websocketpp::http::status_code::service_unavailable);
    return false;
  }
  for (const std::string& offered : connection->get_requested_subprotocols()) {
    if (offered != fg::kSubprotocol) continue;
    connection->select_subprotocol(offered, ec);
    if (!ec) return true;
  }
  std::lock_guard lock(mu);
  ++handshakes_refused;
  connection->set_body("this server speaks the foxglove.websocket.v1 subprotocol only\n");
  return false;
}

void FoxgloveServer::Impl::on_open(Hdl hdl) {
  websocketpp::lib::error_code ec;
  ConnectionPtr connection = ws.get_con_from_hdl(hdl, ec);
  if (ec) return;
  std::string remote = connection->get_remote_endpoint();
  std::string advertise;
  {
    // Registering and taking the channel list in one step: a channel added
    // later is advertised to this client by add_channel, never twice.
    std::lock_guard lock(mu);
    auto client = std::make_shared<Client>(
        Client{connection, ClientSession(next_client_id++, std::move(remote), options.queue_messages)});
    clients.emplace(hdl, std::move(client));
    advertise = fg::advertise_json(channels);
  }
  send_text(connection, fg::server_info_json(options.name, session_id));
  send_text(connection, advertise);
}

void FoxgloveServer::Impl::on_close(Hdl hdl) {
  bool last = false;
  {
    std::lock_guard lock(mu);
    clients.erase(hdl);
    last = clients.empty();
  }
  if (stopping && last) ws.stop();
}

void FoxgloveServer::Impl::on_message(Hdl hdl, const WsServer::message_ptr& message) {
  std::shared_ptr<Client> client = find(hdl);
  if (!client) return;
  if (message->get_opcode() != websocketpp::frame::opcode::text) {
    return answer(client, fg::RequestError{fg::StatusLevel::kError,
                                           "binary client messages are not supported (no clientPublish)"});
  }
  std::variant<fg::ClientRequest, fg::RequestError> parsed = fg::parse_client_text(message->get_payload());
  if (auto* error = std::get_if<fg::RequestError>(&parsed)) return answer(client, *error);
  const fg::ClientRequest& request = std::get<fg::ClientRequest>(parsed);
  std::optional<fg::RequestError> error;
  {
    std::lock_guard lock(mu);
    if (auto* sub = std::get_if<fg::SubscribeRequest>(&request)) {
      auto exists = [this](uint32_t id) { return id >= 1 && id <= channels.size(); };
      error = client->session.subscribe(*sub, exists);
    } else {
      error = client->session.unsubscribe(std::get<fg::UnsubscribeRequest>(request));
    }
  }
  answer(client, error);
}

void FoxgloveServer::Impl::answer(const std::shared_ptr<Client>& client, const std::optional<fg::RequestError>& error) {
  if (!error) return;
  {
    std::lock_guard lock(mu);
    client->session.count_protocol_error();
    ++total_protocol_errors;
  }
  // A client that floods requests and never reads gets no more answers
  // once its send queue is long: the count above still tells.
  if (client->connection->get_buffered_amount() > kMaxControlBacklogBytes) return;
  send_text(client->connection, fg::status_json(error->level, error->message));
}

void FoxgloveServer::Impl::send_text(const ConnectionPtr& connection, const std::string& text) {
  // An error means the connection is closing: nothing to do.
  (void)connection->send(text, websocketpp::frame::opcode::text);
}

void FoxgloveServer::Impl::post_pump() {
  if (pump_posted.exchange(true)) return;
  asio::post(ws.get_io_service(), [this] {
    pump_posted = false;
    pump_all();
  });
}

void FoxgloveServer::Impl::arm_pump_timer() {
  pump_timer->expires_after(kPumpPeriod);
  pump_timer->async_wait([this](const asio::error_code& e) {
    if (e || stopping) return;
    pump_all();
    arm_pump_timer();
  });
}

void FoxgloveServer::Impl::pump_all() {
  if (stopping) return;
  std::vector<std::shared_ptr<Client>> snapshot;
  {
    std::lock_guard lock(mu);
    for (auto& [hdl, client] : clients) {
      if (client->session.queued() > 0) snapshot.push_back(client);
    }
  }
  for (const auto& client : snapshot) pump(*client);
}

void FoxgloveServer::Impl::pump(Client& client) {
  // Sent outside the lock: a failing send may call on_close, which locks.
  while (client.connection->get_buffered_amount() < kMaxHandedBytes) {
    std::optional<std::string> frame;
    {
      std::lock_guard lock(mu);
      frame = client.session.take_frame();
      if (!frame) return;
      ++total_sent;
    }
    if (client.connection->send(*frame, websocketpp::frame::opcode::binary)) return;
  }
}

}  // namespace actformer::recording
