#pragma once

/// Umbrella header: the whole public surface of rlnav::nn (docs/nn.md).
#include "rlnav/nn/activation.h"
#include "rlnav/nn/dense.h"
#include "rlnav/nn/init.h"
#include "rlnav/nn/layer.h"
#include "rlnav/nn/loss.h"
#include "rlnav/nn/lstm.h"
#include "rlnav/nn/optimizer.h"
#include "rlnav/nn/parameters.h"
#include "rlnav/nn/sequential.h"
#include "rlnav/nn/serialization.h"
#include "rlnav/nn/types.h"
