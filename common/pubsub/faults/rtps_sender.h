#pragma once
// Who sent one RTPS datagram, and which participant an SPDP announcement
// names, read straight from the bytes. The fault injector uses them to
// aim its faults at the datagrams of one node (`from=`): a datagram's
// sender is the GUID prefix of its RTPS header, and a participant's name
// comes from the PID_ENTITY_NAME of the DATA(p) that announces it
// (PID_PARTICIPANT_GUID gives its prefix, so a relayed announcement names
// the right participant).
//
// Never reads outside [data, data + size); a malformed or truncated
// datagram yields nothing. DDS-Security's RTPS protection encrypts what
// follows the RTPS header, and the SPDP announcements carry the identity
// tokens in the clear, so both readings should hold in a secure domain;
// the tests check plain domains only.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace actformer::pubsub {

using RtpsGuidPrefix = std::array<uint8_t, 12>;

// The GUID prefix in the RTPS header; nothing if this is no RTPS datagram.
std::optional<RtpsGuidPrefix> rtps_sender(const uint8_t* data, std::size_t size);

struct AnnouncedParticipant {
  RtpsGuidPrefix prefix{};
  std::string name;
};

// The participant announced by the first SPDP DATA(p) of the datagram that
// carries both its GUID and its name.
std::optional<AnnouncedParticipant> announced_participant(const uint8_t* data, std::size_t size);

}  // namespace actformer::pubsub
