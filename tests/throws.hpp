#pragma once
// A refusal checked for its reason: the exception's type and what its
// message names, so that a call refused for some other reason fails.
#include <gtest/gtest.h>

#include <exception>
#include <string>

// Whether `f` throws an E whose message contains `part`.
template <typename E, typename F>
::testing::AssertionResult throws(F&& f, const std::string& part) {
    try {
        f();
    } catch (const E& e) {
        if (std::string(e.what()).find(part) != std::string::npos) return ::testing::AssertionSuccess();
        return ::testing::AssertionFailure() << "threw \"" << e.what() << "\", which does not say \"" << part << "\"";
    } catch (const std::exception& e) {
        return ::testing::AssertionFailure() << "threw another type: " << e.what();
    }
    return ::testing::AssertionFailure() << "threw nothing";
}
