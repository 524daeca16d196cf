#include "common/pubsub/faults/fault_transport.h"

#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <spdlog/spdlog.h>

#include "common/pubsub/faults/fault_injector.h"

namespace actformer::pubsub {
namespace {
namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;
using Clock = FaultInjector::Clock;

constexpr std::size_t kMaxHeldBytes = 256u << 20;

struct FaultTransportDescriptor final : rtps::ChainingTransportDescriptor {
  FaultTransportDescriptor(std::shared_ptr<rtps::TransportDescriptorInterface> low, FaultSpec s, std::string node)
      : rtps::ChainingTransportDescriptor(std::move(low)), spec(std::move(s)), node_name(std::move(node)) {}
  rtps::TransportInterface* create_transport() const override;

  FaultSpec spec;
  std::string node_name;
};

// Datagrams held back, delivered in due-time order by one thread.
class DelayLine {
 public:
  struct Datagram {
    rtps::TransportReceiverInterface* next;
    std::vector<octet> bytes;
    Locator_t local, remote;
  };

  DelayLine() : thread_([this] { run(); }) {}
  ~DelayLine() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }

  // False (nothing held) when the bound would be exceeded.
  bool hold(Clock::time_point due, Datagram datagram) {
    std::lock_guard lock(mutex_);
    if (held_bytes_ + datagram.bytes.size() > kMaxHeldBytes) return false;
    held_bytes_ += datagram.bytes.size();
    queue_.emplace(std::make_pair(due, sequence_++), std::move(datagram));
    wake_.notify_all();
    return true;
  }

  // Forgets every datagram for the channel at `local`, and waits out a
  // delivery in flight, so the channel's receiver can be destroyed.
  void forget(const Locator_t& local) {
    {
      std::lock_guard lock(mutex_);
      for (auto it = queue_.begin(); it != queue_.end();) {
        if (it->second.local == local) {
          held_bytes_ -= it->second.bytes.size();
          it = queue_.erase(it);
        } else {
          ++it;
        }
      }
    }
    std::lock_guard delivering(delivery_mutex_);
  }

 private:
  void run() {
    std::unique_lock lock(mutex_);
    while (!stopping_) {
      if (queue_.empty()) {
        wake_.wait(lock);
        continue;
      }
      const Clock::time_point due = queue_.begin()->first.first;
      if (Clock::now() < due) {
        wake_.wait_until(lock, due);
        continue;
      }
      Datagram datagram = std::move(queue_.begin()->second);
      queue_.erase(queue_.begin());
      held_bytes_ -= datagram.bytes.size();
      std::unique_lock delivering(delivery_mutex_);
      lock.unlock();
      datagram.next->OnDataReceived(datagram.bytes.data(), static_cast<uint32_t>(datagram.bytes.size()), datagram.local,
                                    datagram.remote);
      delivering.unlock();
      lock.lock();
    }
  }

  std::mutex mutex_, delivery_mutex_;
  std::condition_variable wake_;
  std::map<std::pair<Clock::time_point, uint64_t>, Datagram> queue_;
  std::size_t held_bytes_ = 0;
  uint64_t sequence_ = 0;
  bool stopping_ = false;
  std::thread thread_;
};

class FaultTransport final : public rtps::ChainingTransport {
 public:
  explicit FaultTransport(const FaultTransportDescriptor& descriptor)
      : rtps::ChainingTransport(descriptor), injector_(descriptor.spec, descriptor.node_name) {
    spdlog::warn("faults[{}]: injecting {}", descriptor.node_name, descriptor.spec.to_string());
  }
  ~FaultTransport() override { spdlog::info("{}", injector_.summary()); }

  rtps::TransportDescriptorInterface* get_configuration() override { return low_level_transport_->get_configuration(); }

  bool send(eprosima::fastrtps::rtps::SenderResource* low, const octet* buffer, uint32_t size,
            eprosima::fastrtps::rtps::LocatorsIterator* begin, eprosima::fastrtps::rtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override {
    if (injector_.blocks_send()) return true;  // swallowed as a cut link would
    return low->send(buffer, size, begin, end, timeout);
  }

  void receive(rtps::TransportReceiverInterface* next, const octet* buffer, uint32_t size, const Locator_t& local,
               const Locator_t& remote) override {
    const FaultInjector::Verdict verdict = injector_.on_receive(buffer, size);
    if (verdict.drop) return;
    const bool copy = verdict.corrupt_at < size || verdict.delay.count() > 0;
    std::vector<octet> bytes;
    if (copy) {
      bytes.assign(buffer, buffer + size);
      if (verdict.corrupt_at < size) bytes[verdict.corrupt_at] ^= verdict.corrupt_xor;
    }
    const int copies = verdict.duplicate ? 2 : 1;
    for (int i = 0; i < copies; ++i) {
      if (verdict.delay.count() == 0) {
        next->OnDataReceived(copy ? bytes.data() : buffer, size, local, remote);
      } else if (!delay_line_.hold(Clock::now() + verdict.delay, {next, bytes, local, remote})) {
        injector_.count_delay_overflow();
      }
    }
  }

  bool CloseInputChannel(const Locator_t& locator) override {
    delay_line_.forget(locator);
    return rtps::ChainingTransport::CloseInputChannel(locator);
  }

 private:
  FaultInjector injector_;
  DelayLine delay_line_;  // after the injector: destroyed first, its thread stops
};

rtps::TransportInterface* FaultTransportDescriptor::create_transport() const { return new FaultTransport(*this); }

}  // namespace

std::shared_ptr<rtps::TransportDescriptorInterface> with_faults(std::shared_ptr<rtps::TransportDescriptorInterface> low_level,
                                                               const FaultSpec& spec, const std::string& node_name) {
  return std::make_shared<FaultTransportDescriptor>(std::move(low_level), spec, node_name);
}

}  // namespace actformer::pubsub
