// A test fixture with one validated vk::Context per test (each test runs in its own process under
// ctest); TearDown fails the test on any validation message, printing them all.
#pragma once
#include <memory>
#include <mutex>
#include <string>

#include <gtest/gtest.h>

#include "vulkan/context.h"

namespace bvxtest {

struct MessageLog {
    std::mutex mutex;
    std::string all;
    void add(const char* m) {
        std::lock_guard<std::mutex> lock(mutex);
        all += std::string(m) + "\n";
    }
};

class ValidatedContextTest : public ::testing::Test {
protected:
    void SetUp() override {
        bvx::VulkanDeviceDesc d;
        d.validation = true;
        auto log = mLog;
        d.onMessage = [log](bvx::VulkanMessageSeverity, const char* m) { log->add(m); };
        auto ctx = bvx::vk::Context::create(d);
        ASSERT_TRUE(ctx.isOk()) << ctx.status().message();
        mCtx = *ctx;
    }
    void TearDown() override {
        if (mCtx) {
            EXPECT_EQ(mCtx->validationMessages(), 0u) << mLog->all;
        }
    }

    std::shared_ptr<MessageLog> mLog = std::make_shared<MessageLog>();
    std::shared_ptr<bvx::vk::Context> mCtx;
};

}  // namespace bvxtest
