// A small command-line parser: `--name value`, `--name=value`, flags and positionals, and strict
// number parsing for option values (whole string, no sign where unsigned, no overflow, finite).
#pragma once
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <system_error>
#include <vector>

namespace bvxtool {

// A non-negative decimal integer, the whole string: no sign, no spaces, no overflow.
inline bool parseUnsigned(const std::string& v, unsigned long long& x) {
    if (v.empty() || v[0] < '0' || v[0] > '9') return false;
    auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
    return ec == std::errc() && p == v.data() + v.size();
}
// A finite decimal number, the whole string (no "nan", "inf", spaces or trailing characters).
inline bool parseFinite(const std::string& v, double& x) {
    const char* b = v.data();
    if (!v.empty() && v[0] == '+') ++b;  // from_chars takes no '+'
    if (b == v.data() + v.size()) return false;
    auto [p, ec] = std::from_chars(b, v.data() + v.size(), x);
    return ec == std::errc() && p == v.data() + v.size() && std::isfinite(x);
}
// `count` finite numbers separated by `sep`, the whole string.
inline bool parseFiniteList(const std::string& s, double* v, int count, char sep = ',') {
    std::size_t p = 0;
    for (int i = 0; i < count; ++i) {
        const std::size_t q = i + 1 < count ? s.find(sep, p) : s.size();
        if (q == std::string::npos || !parseFinite(s.substr(p, q - p), v[i])) return false;
        p = q + 1;
    }
    return true;
}

class Args {
public:
    // `valued` options take a value; `flags` do not. Returns an error message, empty when fine.
    std::string parse(int argc, char** argv, int first, const std::set<std::string>& valued, const std::set<std::string>& flags) {
        for (int i = first; i < argc; ++i) {
            std::string a = argv[i];
            if (a.rfind("--", 0) != 0 || a == "--") {
                mPositional.push_back(a);
                continue;
            }
            std::string name = a.substr(2), value;
            bool hasValue = false;
            if (auto eq = name.find('='); eq != std::string::npos) {
                value = name.substr(eq + 1);
                name = name.substr(0, eq);
                hasValue = true;
            }
            if (flags.count(name)) {
                if (hasValue) return "option --" + name + " takes no value";
                mValues[name] = "";
            } else if (valued.count(name)) {
                if (!hasValue) {
                    if (i + 1 >= argc) return "option --" + name + " needs a value";
                    value = argv[++i];
                }
                mValues[name] = value;
            } else {
                return "unknown option --" + name;
            }
        }
        return {};
    }
    bool has(const std::string& n) const { return mValues.count(n) > 0; }
    std::string get(const std::string& n, const std::string& def = {}) const {
        auto it = mValues.find(n);
        return it == mValues.end() ? def : it->second;
    }
    // Parses an unsigned integer option; nullopt (with `error` set) when malformed or too large
    // for 64 bits.
    std::optional<unsigned long long> getUnsigned(const std::string& n, unsigned long long def, std::string& error) const {
        if (!has(n)) return def;
        const std::string v = get(n);
        unsigned long long x = 0;
        if (!parseUnsigned(v, x)) {
            const bool digits = !v.empty() && v.find_first_not_of("0123456789") == std::string::npos;
            error = digits ? "--" + n + " " + v + " is out of range (more than 18446744073709551615)"
                           : "--" + n + " expects a non-negative integer, got '" + v + "'";
            return std::nullopt;
        }
        return x;
    }
    // As getUnsigned, and within lo..hi (the limit named in the error).
    std::optional<unsigned long long> getUnsignedIn(const std::string& n, unsigned long long def, unsigned long long lo,
                                                    unsigned long long hi, std::string& error) const {
        auto x = getUnsigned(n, def, error);
        if (x && has(n) && (*x < lo || *x > hi)) {
            error = "--" + n + " must be " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + get(n);
            return std::nullopt;
        }
        if (!x && error.find("out of range") != std::string::npos)
            error = "--" + n + " must be " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + get(n);
        return x;
    }
    // A finite number option; nullopt (with `error` set) when malformed, NaN or infinite.
    std::optional<double> getFinite(const std::string& n, double def, std::string& error) const {
        if (!has(n)) return def;
        double x = 0;
        if (!parseFinite(get(n), x)) {
            error = "--" + n + " expects a finite number, got '" + get(n) + "'";
            return std::nullopt;
        }
        return x;
    }
    const std::vector<std::string>& positional() const { return mPositional; }

private:
    std::map<std::string, std::string> mValues;
    std::vector<std::string> mPositional;
};

}  // namespace bvxtool
