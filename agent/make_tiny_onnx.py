#!/usr/bin/python3
"""Writes a tiny ONNX backbone for tests and examples: one convolution with a
stride x stride kernel and stride `stride`, padded so the output is
ceil(H / stride) x ceil(W / stride). Output channel c is (c + 1) times the
mean of the block's R, G and B values (zero padding counts as 0), so its
output can be checked by hand.

  /usr/bin/python3 agent/make_tiny_onnx.py --out tiny.onnx --width 64 --height 48
"""
import argparse

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--width", type=int, default=64)
    parser.add_argument("--height", type=int, default=48)
    parser.add_argument("--stride", type=int, default=8)
    parser.add_argument("--channels", type=int, default=4)
    a = parser.parse_args()
    s = a.stride
    pad_h = (-a.height) % s
    pad_w = (-a.width) % s
    weight = np.zeros((a.channels, 3, s, s), dtype=np.float32)
    for c in range(a.channels):
        weight[c] = (c + 1) / (3.0 * s * s)
    conv = helper.make_node("Conv", ["image", "weight"], ["features"], kernel_shape=[s, s], strides=[s, s],
                            pads=[0, 0, pad_h, pad_w])
    graph = helper.make_graph(
        [conv], "tiny_backbone",
        [helper.make_tensor_value_info("image", TensorProto.FLOAT, [1, 3, a.height, a.width])],
        [helper.make_tensor_value_info("features", TensorProto.FLOAT,
                                       [1, a.channels, (a.height + pad_h) // s, (a.width + pad_w) // s])],
        [numpy_helper.from_array(weight, "weight")])
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 11)])
    onnx.checker.check_model(model)
    onnx.save(model, a.out)


if __name__ == "__main__":
    main()
