#include "training/onnx_export.h"

#include <initializer_list>
#include <string>
#include <variant>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <onnx/onnx_pb.h>

#include "common/core/whole_file.h"

namespace actformer::training {
namespace {

// ONNX 1.6: IR version 6 is the one that came with opset 11.
constexpr int64_t kIrVersion = 6;

void add_ints(onnx::NodeProto* node, const char* name, std::initializer_list<int64_t> values) {
  onnx::AttributeProto* a = node->add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INTS);
  for (int64_t v : values) a->add_ints(v);
}

void add_int(onnx::NodeProto* node, const char* name, int64_t value) {
  onnx::AttributeProto* a = node->add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INT);
  a->set_i(value);
}

// A float initializer, its values as little-endian raw_data (x86/ARM hosts).
void add_initializer(onnx::GraphProto* graph, const std::string& name, const torch::Tensor& t) {
  const torch::Tensor values = t.detach().to(torch::kCPU, torch::kFloat32).contiguous();
  onnx::TensorProto* init = graph->add_initializer();
  init->set_name(name);
  init->set_data_type(onnx::TensorProto::FLOAT);
  for (int64_t d : values.sizes()) init->add_dims(d);
  init->set_raw_data(std::string(reinterpret_cast<const char*>(values.data_ptr<float>()),
                                 static_cast<std::size_t>(values.numel()) * sizeof(float)));
}

void set_float_shape(onnx::ValueInfoProto* value, const std::string& name,
                     std::initializer_list<std::variant<int64_t, std::string, std::monostate>> dims) {
  value->set_name(name);
  onnx::TypeProto_Tensor* tensor = value->mutable_type()->mutable_tensor_type();
  tensor->set_elem_type(onnx::TensorProto::FLOAT);
  onnx::TensorShapeProto* shape = tensor->mutable_shape();
  for (const auto& d : dims) {
    onnx::TensorShapeProto_Dimension* dim = shape->add_dim();
    if (const auto* v = std::get_if<int64_t>(&d)) dim->set_dim_value(*v);
    if (const auto* p = std::get_if<std::string>(&d)) dim->set_dim_param(*p);
  }
}

}  // namespace

Result<std::string> onnx_bytes(const BackboneNet& net) {
  onnx::ModelProto model;
  model.set_ir_version(kIrVersion);
  model.set_producer_name(kBackboneProducer);
  model.set_domain("actformer");
  model.set_model_version(1);
  model.set_doc_string(std::string("ActFormer image backbone: RGB [0, 1]") + (net->options.rays ? ", pixel rays" : "") +
                       (net->options.ground_depth ? ", ground-plane depth" : "") + " -> features at stride 8 (training/backbone_net.h)");
  onnx::OperatorSetIdProto* opset = model.add_opset_import();
  opset->set_domain("");
  opset->set_version(kBackboneOpset);
  onnx::StringStringEntryProto* stride = model.add_metadata_props();
  stride->set_key("stride");
  stride->set_value(std::to_string(BackboneNetImpl::kStride));

  onnx::GraphProto* graph = model.mutable_graph();
  graph->set_name("actformer_backbone");
  set_float_shape(graph->add_input(), kBackboneInput, {int64_t{1}, int64_t{net->options.input_channels()}, std::string("height"), std::string("width")});

  const std::vector<BackboneLayer> layers = net->layers();
  if (layers.empty()) return Status::invalid_argument("the backbone has no layers");
  std::string x = kBackboneInput;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const BackboneLayer& layer = layers[i];
    if (layer.weight.dim() != 4 || layer.weight.size(2) != layer.weight.size(3) || !layer.bias.defined() ||
        layer.bias.dim() != 1 || layer.bias.size(0) != layer.weight.size(0)) {
      return Status::invalid_argument(layer.name + ": not a square conv with a bias");
    }
    const bool last = i + 1 == layers.size();
    const std::string weight = layer.name + ".weight", bias = layer.name + ".bias";
    add_initializer(graph, weight, layer.weight);
    add_initializer(graph, bias, layer.bias);

    onnx::NodeProto* conv = graph->add_node();
    conv->set_name(layer.name);
    conv->set_op_type("Conv");
    conv->add_input(x);
    conv->add_input(weight);
    conv->add_input(bias);
    const std::string conv_out = last && !layer.relu ? std::string(kBackboneOutput) : layer.name + ".conv";
    conv->add_output(conv_out);
    const int64_t k = layer.weight.size(2), s = layer.stride, p = layer.padding, d = layer.dilation;
    add_ints(conv, "dilations", {d, d});
    add_int(conv, "group", 1);
    add_ints(conv, "kernel_shape", {k, k});
    add_ints(conv, "pads", {p, p, p, p});
    add_ints(conv, "strides", {s, s});
    x = conv_out;

    if (layer.relu) {
      onnx::NodeProto* relu = graph->add_node();
      relu->set_name(layer.name + ".relu");
      relu->set_op_type("Relu");
      relu->add_input(x);
      x = last ? std::string(kBackboneOutput) : layer.name + ".relu";
      relu->add_output(x);
    }
  }
  const int64_t channels = layers.back().weight.size(0);
  set_float_shape(graph->add_output(), kBackboneOutput, {int64_t{1}, channels, std::monostate{}, std::monostate{}});

  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    if (!model.SerializeToCodedStream(&coded)) return Status::invalid_argument("ONNX model does not serialize");
  }
  return bytes;
}

Status export_onnx(const BackboneNet& net, const std::string& path) {
  Result<std::string> bytes = onnx_bytes(net);
  if (!bytes.is_ok()) return bytes.status();
  return write_whole_file(path, *bytes);
}

}  // namespace actformer::training
