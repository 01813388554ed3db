// Small .gltf files with one embedded base64 buffer, written to a temporary folder, for the
// animation tests. JSON sections are written by hand so that tests can make them wrong on purpose.
#pragma once
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "test_files.h"

namespace bvxtest {

enum ComponentType : int { kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125, kFloat = 5126 };

struct SynthGltf {
    std::string bin;
    std::vector<std::string> views, accessors;
    // JSON array bodies (without brackets); empty ones are left out.
    std::string nodes, meshes, skins, animations;
    std::string scenes = "{\"nodes\":[0]}";

    // Appends `data` as one accessor of `count` elements of `type` ("SCALAR", "VEC3", ...).
    template <typename T>
    int add(const std::vector<T>& data, int componentType, std::size_t count, const char* type, bool normalized = false) {
        while (bin.size() % 4) bin.push_back('\0');
        std::size_t at = bin.size();
        bin.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T));
        views.push_back("{\"buffer\":0,\"byteOffset\":" + std::to_string(at) + ",\"byteLength\":" +
                        std::to_string(data.size() * sizeof(T)) + "}");
        accessors.push_back("{\"bufferView\":" + std::to_string(views.size() - 1) + ",\"componentType\":" +
                            std::to_string(componentType) + ",\"count\":" + std::to_string(count) + ",\"type\":\"" +
                            type + "\"" + (normalized ? ",\"normalized\":true" : "") + "}");
        return int(accessors.size() - 1);
    }
    int floats(const std::vector<float>& v, const char* type) {
        const std::string t = type;
        const std::size_t n = t == "SCALAR" ? 1 : t == "VEC3" ? 3 : t == "VEC4" ? 4 : t == "MAT4" ? 16 : 1;
        return add(v, kFloat, v.size() / n, type);
    }

    static std::string join(const std::vector<std::string>& v) {
        std::string s;
        for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
        return s;
    }
    std::string json() const {
        std::string s = "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[" + scenes + "]";
        s += ",\"nodes\":[" + nodes + "]";
        if (!meshes.empty()) s += ",\"meshes\":[" + meshes + "]";
        if (!skins.empty()) s += ",\"skins\":[" + skins + "]";
        if (!animations.empty()) s += ",\"animations\":[" + animations + "]";
        s += ",\"buffers\":[{\"byteLength\":" + std::to_string(bin.size()) +
             ",\"uri\":\"data:application/octet-stream;base64," + base64(bin) + "\"}]";
        s += ",\"bufferViews\":[" + join(views) + "],\"accessors\":[" + join(accessors) + "]}";
        return s;
    }
};

// One animation with one sampler and one channel, as JSON.
inline std::string oneChannelAnimation(int input, int output, const char* interpolation, int node, const char* path,
                                       const char* name = "anim") {
    return std::string("{\"name\":\"") + name + "\",\"samplers\":[{\"input\":" + std::to_string(input) +
           ",\"output\":" + std::to_string(output) + ",\"interpolation\":\"" + interpolation +
           "\"}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":" + std::to_string(node) + ",\"path\":\"" + path +
           "\"}}]}";
}

}  // namespace bvxtest
