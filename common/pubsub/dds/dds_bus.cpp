#include "common/pubsub/dds/dds_bus.h"

#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <spdlog/spdlog.h>

#include "common/pubsub/dds/dds_profiles.h"
#include "common/pubsub/dds/dds_types.h"
#include "common/pubsub/dds/peer_identity.h"

namespace actformer::pubsub {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

// A participant with one publisher, one subscriber, its registered types and
// topics, and the names of the participants it discovered. In a secure
// domain a peer keeps its declared name only if its authenticated identity
// vouches for it (PeerIdentity); otherwise it is "unverified(NAME)".
class DdsParticipant : public dds::DomainParticipantListener {
 public:
  ~DdsParticipant() override {
    if (participant_ == nullptr) return;
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  Status open(const std::string& node_name, const TransportConfig& config) {
    if (!config.security_dir.empty()) {
      auto files = security_files(config.security_dir, node_name);
      if (!files.is_ok()) return files.status();
      auto identity = PeerIdentity::from_certificate(files->certificate);
      if (!identity.is_ok()) return identity.status();
      identity_.emplace(std::move(identity).value());
    }
    participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(
        config.domain_id, dds_profiles::participant_qos(node_name, config), this, dds::StatusMask::none());
    if (participant_ == nullptr) return Status::transport("Fast DDS refused the participant for '" + node_name + "'");
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) return Status::transport("Fast DDS refused publisher/subscriber");
    return Status::ok();
  }

  Result<dds::Topic*> topic(const TopicSpec& spec) {
    std::lock_guard lock(mutex_);
    const std::string& type_name = spec.type->type_name();
    if (participant_->find_type(type_name).empty()) {
      dds::TopicDataType* data_type = new_topic_data_type(*spec.type);
      if (data_type == nullptr) return Status::invalid_argument("no DDS type for " + type_name);
      dds::TypeSupport type(data_type);
      if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
        return Status::transport("cannot register type " + type_name);
      }
    }
    if (auto it = topics_.find(spec.name); it != topics_.end()) {
      if (it->second->get_type_name() != type_name) {
        return Status::invalid_argument("topic '" + spec.name + "' carries " + it->second->get_type_name() + ", not " +
                                        type_name);
      }
      return it->second;
    }
    dds::Topic* topic = participant_->create_topic(spec.name, type_name, dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) return Status::transport("cannot create topic " + spec.name);
    topics_[spec.name] = topic;
    return topic;
  }

  std::string peer_name(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
    std::lock_guard lock(mutex_);
    if (auto it = peer_names_.find(prefix); it != peer_names_.end()) return it->second;
    std::ostringstream unknown;
    unknown << prefix;
    return unknown.str();
  }

  void on_participant_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    const auto& prefix = info.info.m_guid.guidPrefix;
    std::string name = info.info.m_participantName.to_string();
    GuidPrefixBytes bytes;
    std::copy(std::begin(prefix.value), std::end(prefix.value), bytes.begin());
    if (identity_ && !identity_->vouches(name, bytes)) {
      std::ostringstream guid;
      guid << prefix;
      spdlog::warn("DDS-Security: a peer calls itself '{}' but its GUID {} comes from another identity's certificate", name, guid.str());
      name = "unverified(" + name + ")";
    }
    std::lock_guard lock(mutex_);
    peer_names_[prefix] = std::move(name);
  }

  dds::DomainParticipant* participant() { return participant_; }
  dds::Publisher* publisher() { return publisher_; }
  dds::Subscriber* subscriber() { return subscriber_; }

 private:
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, dds::Topic*> topics_;
  std::map<eprosima::fastrtps::rtps::GuidPrefix_t, std::string> peer_names_;
  std::optional<PeerIdentity> identity_;  // secure domains only
};

namespace {

// The remote endpoints one of ours has matched, by GUID, named by their
// participants (listeners add and remove them; any thread reads).
class MatchedEndpoints {
 public:
  void update(const eprosima::fastrtps::rtps::InstanceHandle_t& handle, int32_t count_change) {
    eprosima::fastrtps::rtps::GUID_t guid;
    eprosima::fastrtps::rtps::iHandle2GUID(guid, handle);
    std::lock_guard lock(mutex_);
    if (count_change > 0) {
      guids_.insert(guid);
    } else if (count_change < 0) {
      guids_.erase(guid);
    }
  }
  std::vector<std::string> nodes(DdsParticipant& owner) const {
    std::lock_guard lock(mutex_);
    std::vector<std::string> names;
    for (const auto& guid : guids_) names.push_back(owner.peer_name(guid.guidPrefix));
    return names;
  }

 private:
  mutable std::mutex mutex_;
  std::set<eprosima::fastrtps::rtps::GUID_t> guids_;
};

class DdsWriter final : public RawWriter, public dds::DataWriterListener {
 public:
  explicit DdsWriter(std::shared_ptr<DdsParticipant> owner) : owner_(std::move(owner)) {}
  ~DdsWriter() override {
    if (writer_ == nullptr) return;
    writer_->set_listener(nullptr);
    owner_->publisher()->delete_datawriter(writer_);
  }
  void attach(dds::DataWriter* writer) { writer_ = writer; }

  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& info) override {
    readers_.update(info.last_subscription_handle, info.current_count_change);
  }
  std::vector<std::string> matched_reader_nodes() const override { return readers_.nodes(*owner_); }

  Status write(const void* sample) override {
    if (writer_->write(const_cast<void*>(sample))) return Status::ok();
    return Status::transport("DataWriter::write failed on " + writer_->get_topic()->get_name());
  }
  std::size_t matched_readers() const override {
    dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return static_cast<std::size_t>(status.current_count);
  }
  Status wait_for_acknowledgments(std::chrono::milliseconds timeout) override {
    const auto ms = timeout.count();
    const eprosima::fastrtps::Duration_t duration(static_cast<int32_t>(ms / 1000),
                                                  static_cast<uint32_t>((ms % 1000) * 1'000'000));
    if (writer_->wait_for_acknowledgments(duration) == ReturnCode_t::RETCODE_OK) return Status::ok();
    return Status::timeout("samples on " + writer_->get_topic()->get_name() + " not acknowledged in time");
  }
  Status set_lifespan(std::chrono::milliseconds lifespan) override {
    if (lifespan.count() < 0) return Status::invalid_argument("a lifespan cannot be negative");
    dds::DataWriterQos qos = writer_->get_qos();
    dds_profiles::set_lifespan(lifespan, qos);
    if (writer_->set_qos(qos) == ReturnCode_t::RETCODE_OK) return Status::ok();
    return Status::transport("Fast DDS refused a lifespan of " + std::to_string(lifespan.count()) + " ms on " + writer_->get_topic()->get_name());
  }

 private:
  std::shared_ptr<DdsParticipant> owner_;
  dds::DataWriter* writer_ = nullptr;
  MatchedEndpoints readers_;
};

class DdsReader final : public RawReader, public dds::DataReaderListener {
 public:
  DdsReader(std::shared_ptr<DdsParticipant> owner, const TopicSpec& spec, RawCallback callback)
      : owner_(std::move(owner)), type_(spec.type), buffer_(type_->create()), callback_(std::move(callback)) {}
  ~DdsReader() override {
    if (reader_ == nullptr) return;
    reader_->set_listener(nullptr);
    std::lock_guard lock(take_mutex_);
    owner_->subscriber()->delete_datareader(reader_);
  }

  void attach(dds::DataReader* reader) { reader_ = reader; }

  void on_data_available(dds::DataReader* reader) override {
    std::lock_guard lock(take_mutex_);
    dds::SampleInfo info;
    while (reader->take_next_sample(buffer_.get(), &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      callback_(buffer_.get(), SampleInfo{owner_->peer_name(info.sample_identity.writer_guid().guidPrefix)});
    }
  }

  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& info) override {
    writers_.update(info.last_publication_handle, info.current_count_change);
  }
  std::vector<std::string> matched_writer_nodes() const override { return writers_.nodes(*owner_); }

  std::size_t matched_writers() const override {
    dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return static_cast<std::size_t>(status.current_count);
  }

 private:
  std::shared_ptr<DdsParticipant> owner_;
  const TypeSupport* type_;
  std::shared_ptr<void> buffer_;  // reused for every take
  RawCallback callback_;
  dds::DataReader* reader_ = nullptr;
  std::mutex take_mutex_;
  MatchedEndpoints writers_;
};

}  // namespace

Result<std::unique_ptr<DdsBus>> DdsBus::create(const std::string& node_name, const TransportConfig& config) {
  if (Status s = config.validate(); !s.is_ok()) return s;
  auto participant = std::make_shared<DdsParticipant>();
  if (Status s = participant->open(node_name, config); !s.is_ok()) return s;
  if (!config.security_dir.empty()) spdlog::info("{}: DDS-Security on, identity and permissions from {}", node_name, config.security_dir);
  return std::unique_ptr<DdsBus>(new DdsBus(node_name, config, std::move(participant)));
}

DdsBus::DdsBus(const std::string& node_name, const TransportConfig& config, std::shared_ptr<DdsParticipant> participant)
    : Bus(node_name, dds_profiles::wire_model(config)), config_(config), participant_(std::move(participant)) {}

DdsBus::~DdsBus() = default;

Result<std::unique_ptr<RawWriter>> DdsBus::open_writer(const TopicSpec& spec) {
  auto topic = participant_->topic(spec);
  if (!topic.is_ok()) return topic.status();
  auto writer = std::make_unique<DdsWriter>(participant_);
  dds::DataWriter* dds_writer = participant_->publisher()->create_datawriter(
      *topic, dds_profiles::writer_qos(spec.qos, config_), writer.get(), dds::StatusMask::publication_matched());
  if (dds_writer == nullptr) return Status::transport("cannot create a writer on " + spec.name);
  writer->attach(dds_writer);
  return std::unique_ptr<RawWriter>(std::move(writer));
}

Result<std::unique_ptr<RawReader>> DdsBus::open_reader(const TopicSpec& spec, RawCallback callback) {
  auto topic = participant_->topic(spec);
  if (!topic.is_ok()) return topic.status();
  auto reader = std::make_unique<DdsReader>(participant_, spec, std::move(callback));
  dds::DataReader* dds_reader = participant_->subscriber()->create_datareader(
      *topic, dds_profiles::reader_qos(spec.qos), reader.get(), dds::StatusMask::data_available() << dds::StatusMask::subscription_matched());
  if (dds_reader == nullptr) return Status::transport("cannot create a reader on " + spec.name);
  reader->attach(dds_reader);
  return std::unique_ptr<RawReader>(std::move(reader));
}

}  // namespace actformer::pubsub
