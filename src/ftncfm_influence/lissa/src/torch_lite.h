// The Torch headers our .cpp files use: ATen and autograd only, about a third of <torch/torch.h>'s
// compile time. Private to this library's sources.
#pragma once

#include <ATen/ATen.h>
#include <torch/csrc/autograd/autograd.h>
#include <torch/csrc/autograd/generated/variable_factories.h>
