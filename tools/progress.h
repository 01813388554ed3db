// A progress line on stderr for long runs (bench, voxelize --frames), only when stderr is a
// terminal: redirected output and the tests' logs stay free of carriage returns.
#pragma once
#include <cstdarg>
#include <cstdio>

#include <unistd.h>

namespace bvxtool {

class Progress {
public:
    Progress() : mOn(isatty(fileno(stderr)) != 0) {}
    ~Progress() { done(); }
    // Rewrites the line: printf-style text.
    void update(const char* fmt, ...) __attribute__((format(printf, 2, 3))) {
        if (!mOn) return;
        char buf[160];
        va_list ap;
        va_start(ap, fmt);
        std::vsnprintf(buf, sizeof buf, fmt, ap);
        va_end(ap);
        std::fprintf(stderr, "\r\033[K%s", buf);
        std::fflush(stderr);
        mShown = true;
    }
    // Clears the line (before other output, and at the end).
    void done() {
        if (mOn && mShown) std::fprintf(stderr, "\r\033[K");
        mShown = false;
    }

private:
    bool mOn;
    bool mShown = false;
};

}  // namespace bvxtool
