// Umbrella header: the whole public surface of rlnav::encoder (docs/encoder.md).
#pragma once

#include "rlnav/encoder/collision_dataset.h"
#include "rlnav/encoder/encoder_model.h"
#include "rlnav/encoder/frozen_encoder.h"
#include "rlnav/encoder/training.h"
