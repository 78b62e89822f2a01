// Shared set-up for GPU tests: one lavapipe device per process with the validation layer on, and
// a fixture that fails any test during which the layer said anything.
#pragma once

#include <gtest/gtest.h>

#include "gpu/context.h"
#include "gpu/shader_compiler.h"

namespace wrinkle::test {

Context& gpu();
ShaderCompiler& compiler();

class GpuTest : public ::testing::Test {
 protected:
  void SetUp() override { gpu().resetValidationMessages(); }
  void TearDown() override {
    auto messages = gpu().validationMessages();
    EXPECT_EQ(messages.size(), 0u) << "validation messages:\n" << [&] {
      std::string all;
      for (const auto& m : messages) all += m + "\n";
      return all;
    }();
  }
};

}  // namespace wrinkle::test
