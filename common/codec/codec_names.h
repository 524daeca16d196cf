#pragma once
// The names of the feature codecs (the IDL's FeatureCodec) on command lines,
// in logs and JSON: one table.

#include <string>
#include <string_view>

#include "actformer/msg/common_types.h"
#include "common/core/status.h"

namespace actformer::codec {

const char* codec_name(msg::FeatureCodec codec);  // "fp32", "fp16", "int8", "projected"
Result<msg::FeatureCodec> parse_codec(std::string_view name);
std::string codec_names();                        // "fp32, fp16, int8 or projected"

}  // namespace actformer::codec
