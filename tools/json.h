// A minimal streaming JSON writer for the tools' --json output.
#pragma once
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace bvxtool {

class Json {
public:
    Json& beginObject(const char* key = nullptr) { return open(key, '{'); }
    Json& endObject() { return close('}'); }
    Json& beginArray(const char* key = nullptr) { return open(key, '['); }
    Json& endArray() { return close(']'); }
    Json& value(const char* key, const std::string& s) { return raw(key, quote(s)); }
    Json& value(const char* key, const char* s) { return raw(key, quote(s)); }
    Json& value(const char* key, bool b) { return raw(key, b ? "true" : "false"); }
    Json& value(const char* key, double d) {
        if (!std::isfinite(d)) return raw(key, "null");
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.9g", d);
        return raw(key, buf);
    }
    Json& value(const char* key, unsigned long long u) { return raw(key, std::to_string(u)); }
    Json& value(const char* key, unsigned long u) { return raw(key, std::to_string(u)); }
    Json& value(const char* key, unsigned u) { return raw(key, std::to_string(u)); }
    Json& value(const char* key, int i) { return raw(key, std::to_string(i)); }
    const std::string& str() const { return mOut; }

    static std::string quote(const std::string& s) {
        std::string r = "\"";
        for (unsigned char c : s) {
            if (c == '"' || c == '\\') {
                r += '\\';
                r += char(c);
            } else if (c < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                r += buf;
            } else {
                r += char(c);
            }
        }
        return r + "\"";
    }

private:
    Json& raw(const char* key, const std::string& v) {
        sep();
        if (key) mOut += quote(key) + ": ";
        mOut += v;
        return *this;
    }
    Json& open(const char* key, char c) {
        raw(key, std::string(1, c));
        mFirst.push_back(true);
        return *this;
    }
    Json& close(char c) {
        mFirst.pop_back();
        mOut += c;
        return *this;
    }
    void sep() {
        if (mFirst.empty()) return;
        if (!mFirst.back()) mOut += ", ";
        mFirst.back() = false;
    }
    std::string mOut;
    std::vector<bool> mFirst;
};

}  // namespace bvxtool
