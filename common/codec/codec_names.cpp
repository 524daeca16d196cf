#include "common/codec/codec_names.h"

#include "common/core/name_table.h"

namespace actformer::codec {
namespace {

constexpr NameTable<msg::FeatureCodec, 4> kCodecs{
    "codec",
    {{{msg::CODEC_FP32, "fp32"}, {msg::CODEC_FP16, "fp16"}, {msg::CODEC_INT8, "int8"}, {msg::CODEC_PROJECTED, "projected"}}}};

}  // namespace

const char* codec_name(msg::FeatureCodec codec) { return kCodecs.name(codec); }
Result<msg::FeatureCodec> parse_codec(std::string_view name) { return kCodecs.parse(name); }
std::string codec_names() { return kCodecs.known(); }

}  // namespace actformer::codec
