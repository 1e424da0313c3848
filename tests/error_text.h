// The loader tests' questions about errors: the message a call throws, and whether a text
// contains a part.
#pragma once

#include <functional>
#include <string>

#include "core/error.h"

namespace baryon::test {

// The message of the baryon::Error that `load` throws, or "" when it throws none. Any other
// exception escapes and fails the test.
inline std::string error_of(const std::function<void()>& load) {
    try {
        load();
    } catch (const baryon::Error& e) {
        return e.what();
    }
    return {};
}

inline bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

}  // namespace baryon::test
