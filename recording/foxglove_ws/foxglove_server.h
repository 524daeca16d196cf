#pragma once
// A live view of a run: a Foxglove WebSocket server (subprotocol
// "foxglove.websocket.v1", docs at foxglove/ws-protocol docs/spec.md) that
// is a ChannelSink. Foxglove, or any client of the protocol, connects,
// sees the channels advertised and subscribes to the ones it wants.
//
// Threads: add_channel, write and counters are called from the run's
// thread (one thread, as for any sink); the network runs on the server's
// own thread (at idle priority: common/core/idle_thread.h), started by
// start() and joined by the destructor.
//
// write never blocks on the network. Each client has a queue of at most
// `queue_messages` frames; when it is full the oldest frame is dropped and
// counted. Frames move from the queue to the socket only while the
// connection's own send buffer holds less than a fixed small amount, so a
// client that stops reading costs the writer nothing but the drop counter,
// and the memory it holds is bounded by its queue plus that amount.
//
// What the server accepts from a client: `subscribe` and `unsubscribe`.
// Anything else (not JSON, an unknown op, an unknown channel, a binary
// message, ...) is answered with a `status` message (level 2, error, for
// malformed requests; level 1, warning, for well-formed ones it cannot
// serve) and counted as one protocol error per offending message. Client
// messages over 64 KiB close the connection; a client holds at most 4096
// subscriptions; at most 64 clients are served at once (the next
// handshake is refused with HTTP 503).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/core/status.h"
#include "recording/channel_sink.h"

namespace actformer::recording {

struct FoxgloveServerOptions {
  std::string host = "127.0.0.1";   // an IPv4 or IPv6 address to listen on
  uint16_t port = 0;                 // 0: the system picks a free one (see port())
  std::string name = "actformer-dds";  // serverInfo's name
  std::size_t queue_messages = 256;  // frames queued per client before drop-oldest; > 0
};

// One connected client, as of the call.
struct FoxgloveClientCounters {
  uint64_t client_id = 0;      // the server's number for it, from 1, in order of connection
  std::string remote;          // "address:port"
  std::size_t subscriptions = 0;
  std::size_t queued = 0;      // frames waiting in its queue (never over queue_messages)
  uint64_t messages_sent = 0;  // frames handed to its connection
  uint64_t messages_dropped = 0;
  uint64_t protocol_errors = 0;
};

// Totals since start, including clients that have gone.
struct FoxgloveServerCounters {
  std::size_t clients_connected = 0;
  uint64_t messages_sent = 0;
  uint64_t messages_dropped = 0;
  uint64_t protocol_errors = 0;
  uint64_t handshakes_refused = 0;  // without the foxglove.websocket.v1 subprotocol, or too many clients
  uint64_t handler_exceptions = 0;  // caught on the server's thread, which then went on
  std::vector<FoxgloveClientCounters> clients;
};

class FoxgloveServer final : public ChannelSink {
 public:
  // Listens on options.host:options.port and starts the server's thread.
  // Errors: invalid_argument for a host that is no IP address or a zero
  // queue; transport when the address cannot be bound (e.g. port in use).
  static Result<std::unique_ptr<FoxgloveServer>> start(FoxgloveServerOptions options);
  // Stops listening, closes every client (waiting at most about a second
  // for their close handshakes) and joins the server's thread.
  ~FoxgloveServer() override;
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  // The port actually bound.
  uint16_t port() const;

  // Registers the channel (ids from 1) and advertises it to every client
  // connected; errors for an empty topic, a message encoding that is not
  // one of protobuf/json/flatbuffer/cbor/ros1/cdr, or a topic added twice.
  Result<uint16_t> add_channel(const Channel& channel) override;
  // Queues the message for every client subscribed to the channel, stamped
  // with log_time_ns; an error for a channel this server did not give out.
  Status write(uint16_t channel_id, uint64_t log_time_ns, std::string_view payload) override;

  // True while some client subscribes to the channel.
  bool wants(uint16_t channel_id) const override;

  FoxgloveServerCounters counters() const;

  struct Impl;

 private:
  explicit FoxgloveServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace actformer::recording
