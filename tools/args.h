// A small command-line parser: `--name value`, `--name=value`, flags and positionals.
#pragma once
#include <charconv>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace bvxtool {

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
    // Parses an unsigned integer option; nullopt (with `error` set) when malformed.
    std::optional<unsigned long long> getUnsigned(const std::string& n, unsigned long long def, std::string& error) const {
        if (!has(n)) return def;
        const std::string v = get(n);
        unsigned long long x = 0;
        auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
        if (ec != std::errc() || p != v.data() + v.size()) {
            error = "--" + n + " expects a non-negative integer, got '" + v + "'";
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
