# Sourced by the sample tests: synth_models DIR writes small glTF files a careless user might give
# a sample (nothing binary is committed):
#   noanim.gltf       one static triangle, no animation
#   nomesh.gltf       a scene of one empty node: no mesh at all
#   empty.gltf        only the asset header
#   fifo-buffer.gltf  its buffer's URI names a FIFO (buf.fifo)
#   dir-buffer.gltf   ... a directory (buf.dir)
#   huge-buffer.gltf  ... a sparse 2 GB file (buf.huge) for a 36-byte buffer
synth_models() {
    d=$1
    tri='{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"scene":0,"nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],"bufferViews":[{"buffer":0,"byteLength":36}],"buffers":[{"byteLength":36,"uri":"URI"}]}'
    # (0,0,0) (1,0,0) (0,1,0) as float32, base64
    printf '%s\n' "$tri" | sed 's#URI#data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA#' > "$d/noanim.gltf"
    printf '%s\n' '{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"scene":0,"nodes":[{}]}' > "$d/nomesh.gltf"
    printf '%s\n' '{"asset":{"version":"2.0"}}' > "$d/empty.gltf"
    rm -rf "$d/buf.fifo" "$d/buf.dir" "$d/buf.huge"
    mkfifo "$d/buf.fifo" && mkdir "$d/buf.dir" && truncate -s 2G "$d/buf.huge" || return 1
    for k in fifo dir huge; do printf '%s\n' "$tri" | sed "s#URI#buf.$k#" > "$d/$k-buffer.gltf"; done
}
