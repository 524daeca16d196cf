#pragma once
// The Fast DDS backend: one DomainParticipant per bus, named after the node,
// with the transport of a TransportConfig. Writers and readers keep the
// participant alive, so they may outlive the DdsBus object. Callbacks run
// on Fast DDS listener threads.

#include <memory>

#include "common/pubsub/bus.h"
#include "common/pubsub/dds/transport_config.h"

namespace actformer::pubsub {

class DdsParticipant;  // dds_bus.cpp

class DdsBus final : public Bus {
 public:
  // Fails if the config is invalid or Fast DDS refuses the participant.
  static Result<std::unique_ptr<DdsBus>> create(const std::string& node_name, const TransportConfig& config);
  ~DdsBus() override;

  const TransportConfig& config() const { return config_; }

 protected:
  Result<std::unique_ptr<RawWriter>> open_writer(const TopicSpec& spec) override;
  Result<std::unique_ptr<RawReader>> open_reader(const TopicSpec& spec, RawCallback callback) override;

 private:
  DdsBus(const std::string& node_name, const TransportConfig& config, std::shared_ptr<DdsParticipant> participant);

  TransportConfig config_;
  std::shared_ptr<DdsParticipant> participant_;
};

}  // namespace actformer::pubsub
