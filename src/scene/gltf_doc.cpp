// The one C++ file: tinygltf behind the C interface of gltf_doc.h.
//
// Everything from the file is untrusted. The bytes are read here with a size limit, a GLB
// container is checked before tinygltf sees it, tinygltf parses the JSON (images are never
// decoded: the renderer has no use for textures), and every index, accessor and number is
// validated again while the data is copied out. No exception leaves this file.
#include "scene/gltf_doc.h"

#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace {

constexpr size_t kMaxFileBytes = size_t(512) << 20;
constexpr long kMaxTriangles = 2000000;
constexpr int kMaxNodeDepth = 64;
constexpr long kMaxInstances = 100000;

struct LoadError {
    std::string message;
};

[[noreturn]] void fail(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void fail(const char *fmt, ...)
{
    char buf[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    throw LoadError{buf};
}

void copy_name(char *dst, size_t size, const std::string &src)
{
    size_t n = src.size() < size - 1 ? src.size() : size - 1;
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)src[i];
        dst[i] = c < 0x20 ? '?' : (char)c; // names are printed; keep them on one line
    }
    dst[n] = '\0';
}

bool read_file_limited(std::vector<unsigned char> *out, std::string *err, const std::string &path)
{
    FILE *f = fopen(path.c_str(), "rb");
    if (!f) {
        *err = "cannot open '" + path + "': " + strerror(errno);
        return false;
    }
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(f);
        *err = "'" + path + "' is not a regular file";
        return false;
    }
    if ((unsigned long long)st.st_size > kMaxFileBytes) {
        fclose(f);
        *err = "'" + path + "' is larger than the 512 MiB limit";
        return false;
    }
    out->resize((size_t)st.st_size);
    size_t got = st.st_size ? fread(out->data(), 1, out->size(), f) : 0;
    fclose(f);
    if (got != out->size()) {
        *err = "cannot read '" + path + "'";
        return false;
    }
    return true;
}

// tinygltf file-system callbacks: no path expansion, the same size limit as the main file.
bool fs_exists(const std::string &path, void *)
{
    struct stat st;
    return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}
std::string fs_expand(const std::string &path, void *) { return path; }
bool fs_read(std::vector<unsigned char> *out, std::string *err, const std::string &path, void *)
{
    return read_file_limited(out, err, path);
}
bool fs_write(std::string *err, const std::string &, const std::vector<unsigned char> &, void *)
{
    *err = "writing is not supported";
    return false;
}

bool skip_image(tinygltf::Image *, const int, std::string *, std::string *, int, int,
                const unsigned char *, int, void *)
{
    return true;
}

uint32_t read_u32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

// The GLB container (glTF 2.0 §4.4), checked before tinygltf parses it.
void check_glb(const std::vector<unsigned char> &b)
{
    if (b.size() < 20)
        fail("truncated GLB: %zu bytes, the header and a JSON chunk need at least 20", b.size());
    uint32_t version = read_u32(&b[4]), length = read_u32(&b[8]);
    if (version != 2)
        fail("GLB version %u is not supported (only 2)", version);
    if (length != b.size())
        fail("GLB header says %u bytes but the file has %zu (truncated or padded)", length,
             b.size());
    size_t off = 12;
    int chunk = 0;
    while (off < b.size()) {
        if (b.size() - off < 8)
            fail("truncated GLB chunk header at byte %zu", off);
        uint32_t clen = read_u32(&b[off]), ctype = read_u32(&b[off + 4]);
        off += 8;
        if (clen > b.size() - off)
            fail("GLB chunk %d claims %u bytes, only %zu remain", chunk, clen, b.size() - off);
        if (chunk == 0 && ctype != 0x4E4F534Au)
            fail("GLB: the first chunk is not JSON");
        if (chunk == 0 && clen == 0)
            fail("GLB: the JSON chunk is empty");
        if (chunk > 0 && ctype == 0x4E4F534Au)
            fail("GLB: more than one JSON chunk");
        if (chunk == 1 && ctype != 0x004E4942u)
            fail("GLB: the second chunk is not BIN");
        off += clen;
        chunk++;
    }
}

bool is_glb(const std::vector<unsigned char> &b)
{
    return b.size() >= 4 && memcmp(b.data(), "glTF", 4) == 0;
}

std::string dir_of(const std::string &path)
{
    size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

void check_required_extensions(const tinygltf::Model &m)
{
    static const char *known[] = {
        "KHR_materials_ior",      "KHR_materials_dispersion", "KHR_materials_volume",
        "KHR_materials_transmission", "KHR_lights_punctual",  "KHR_texture_transform",
        "KHR_materials_emissive_strength", "KHR_materials_specular", "KHR_materials_clearcoat",
        "KHR_materials_sheen",    "KHR_materials_iridescence", "KHR_materials_unlit",
        "KHR_texture_basisu",     "KHR_materials_variants", "KHR_materials_anisotropy",
        "KHR_mesh_quantization",
    };
    for (const std::string &e : m.extensionsRequired) {
        bool ok = false;
        for (const char *k : known)
            ok = ok || e == k;
        if (!ok)
            fail("required extension '%.80s' is not supported", e.c_str());
    }
}

double finite_or_fail(double v, const char *what)
{
    if (!std::isfinite(v))
        fail("%s is not a finite number", what);
    return v;
}

// ---- column-major 4×4 matrices ----------------------------------------------------------

struct Mat4 {
    double m[16];
};

Mat4 mat_identity()
{
    Mat4 r{};
    r.m[0] = r.m[5] = r.m[10] = r.m[15] = 1.0;
    return r;
}

Mat4 mat_mul(const Mat4 &a, const Mat4 &b)
{
    Mat4 r{};
    for (int c = 0; c < 4; c++)
        for (int row = 0; row < 4; row++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++)
                s += a.m[k * 4 + row] * b.m[c * 4 + k];
            r.m[c * 4 + row] = s;
        }
    return r;
}

Mat4 node_local(const tinygltf::Node &n, int index)
{
    char what[64];
    snprintf(what, sizeof what, "nodes[%d] transform", index);
    Mat4 r = mat_identity();
    if (n.matrix.size() == 16) {
        for (int k = 0; k < 16; k++)
            r.m[k] = finite_or_fail(n.matrix[k], what);
        if (std::fabs(r.m[3]) + std::fabs(r.m[7]) + std::fabs(r.m[11]) > 1e-6 ||
            std::fabs(r.m[15] - 1.0) > 1e-6)
            fail("nodes[%d].matrix is not an affine transform", index);
        return r;
    }
    double t[3] = {0, 0, 0}, s[3] = {1, 1, 1}, q[4] = {0, 0, 0, 1};
    if (n.translation.size() == 3)
        for (int k = 0; k < 3; k++)
            t[k] = finite_or_fail(n.translation[k], what);
    if (n.scale.size() == 3)
        for (int k = 0; k < 3; k++)
            s[k] = finite_or_fail(n.scale[k], what);
    if (n.rotation.size() == 4)
        for (int k = 0; k < 4; k++)
            q[k] = finite_or_fail(n.rotation[k], what);
    double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(qn > 0.0))
        fail("nodes[%d].rotation is not a rotation", index);
    double x = q[0] / qn, y = q[1] / qn, z = q[2] / qn, w = q[3] / qn;
    double rot[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                     2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                     2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
    for (int c = 0; c < 3; c++)
        for (int row = 0; row < 3; row++)
            r.m[c * 4 + row] = rot[c * 3 + row] * s[c];
    r.m[12] = t[0];
    r.m[13] = t[1];
    r.m[14] = t[2];
    return r;
}

// ---- accessors ----------------------------------------------------------------------------

struct AccessorView {
    const unsigned char *base;
    size_t stride, count;
    int component_type, components;
    bool normalized;
};

size_t component_size(int type)
{
    switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
    }
}

AccessorView accessor_view(const tinygltf::Model &m, int index, int components, const char *what)
{
    if (index < 0 || (size_t)index >= m.accessors.size())
        fail("%s: accessor %d does not exist", what, index);
    const tinygltf::Accessor &a = m.accessors[index];
    if (a.sparse.isSparse)
        fail("accessors[%d]: sparse accessors are not supported", index);
    int ncomp = a.type == TINYGLTF_TYPE_SCALAR ? 1 : a.type == TINYGLTF_TYPE_VEC3 ? 3 : 0;
    size_t csize = component_size(a.componentType);
    if (ncomp != components || csize == 0)
        fail("accessors[%d]: type or componentType not usable for %s", index, what);
    if (a.count == 0)
        fail("accessors[%d]: count is 0", index);
    if (a.bufferView < 0 || (size_t)a.bufferView >= m.bufferViews.size())
        fail("accessors[%d].bufferView %d does not exist", index, a.bufferView);
    const tinygltf::BufferView &v = m.bufferViews[a.bufferView];
    if (v.buffer < 0 || (size_t)v.buffer >= m.buffers.size())
        fail("bufferViews[%d].buffer %d does not exist", a.bufferView, v.buffer);
    const std::vector<unsigned char> &data = m.buffers[v.buffer].data;
    if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset)
        fail("bufferViews[%d] lies outside buffers[%d] (%zu bytes)", a.bufferView, v.buffer,
             data.size());
    size_t elem = csize * (size_t)ncomp;
    size_t stride = v.byteStride ? v.byteStride : elem;
    if (stride < elem || stride > 252)
        fail("bufferViews[%d].byteStride %zu is invalid", a.bufferView, stride);
    size_t count = a.count;
    // Last element must end inside the view: offset + (count − 1)·stride + elem ≤ length.
    if (a.byteOffset > v.byteLength || elem > v.byteLength - a.byteOffset ||
        count - 1 > (v.byteLength - a.byteOffset - elem) / stride)
        fail("accessors[%d] reads past the end of bufferViews[%d]", index, a.bufferView);
    return AccessorView{data.data() + v.byteOffset + a.byteOffset, stride, count,
                        a.componentType, ncomp, a.normalized};
}

double read_component(const unsigned char *p, int type, bool normalized)
{
    switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        memcpy(&f, p, 4);
        return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t u;
        memcpy(&u, p, 4);
        return u;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t u;
        memcpy(&u, p, 2);
        return normalized ? u / 65535.0 : u;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
        int16_t s;
        memcpy(&s, p, 2);
        return normalized ? std::fmax(s / 32767.0, -1.0) : s;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
        int8_t s = (int8_t)p[0];
        return normalized ? std::fmax(s / 127.0, -1.0) : s;
    }
    default: return 0.0;
    }
}

// ---- extension values ------------------------------------------------------------------

const tinygltf::Value *ext_member(const tinygltf::ExtensionMap &ext, const char *name,
                                  const char *key)
{
    auto it = ext.find(name);
    if (it == ext.end() || !it->second.IsObject() || !it->second.Has(key))
        return nullptr;
    return &it->second.Get(key);
}

bool ext_number(const tinygltf::ExtensionMap &ext, const char *name, const char *key, double *out,
                const char *where)
{
    const tinygltf::Value *v = ext_member(ext, name, key);
    if (!v)
        return false;
    if (!v->IsNumber())
        fail("%s.extensions.%s.%s is not a number", where, name, key);
    *out = finite_or_fail(v->GetNumberAsDouble(), key);
    return true;
}

struct Loader {
    const tinygltf::Model &m;
    gltf_doc *doc;
    std::vector<gltf_doc_primitive> prims;
    std::vector<gltf_doc_light> lights;
    std::vector<gltf_doc_camera> cameras;
    long triangles = 0, instances = 0;
    std::vector<char> on_stack;

    void materials();
    void walk(int node, const Mat4 &parent, int depth);
    void mesh_instance(int node, const Mat4 &world);
    void primitive(int node, int mesh, int p, const Mat4 &world, bool receiver);
    void light(int node, const Mat4 &world);
    void camera(int node, const Mat4 &world);
};

void Loader::materials()
{
    doc->material_count = (int)m.materials.size();
    doc->materials =
        (gltf_doc_material *)calloc(m.materials.size() ? m.materials.size() : 1, sizeof *doc->materials);
    if (!doc->materials)
        throw std::bad_alloc();
    for (size_t i = 0; i < m.materials.size(); i++) {
        const tinygltf::Material &mat = m.materials[i];
        gltf_doc_material *o = &doc->materials[i];
        char where[40];
        snprintf(where, sizeof where, "materials[%zu]", i);
        copy_name(o->name, sizeof o->name, mat.name);
        o->ior = 1.5;
        o->attenuation_distance = INFINITY;
        o->attenuation_color[0] = o->attenuation_color[1] = o->attenuation_color[2] = 1.0;
        const auto &ext = mat.extensions;
        o->has_ior = ext.count("KHR_materials_ior") > 0;
        o->has_dispersion = ext.count("KHR_materials_dispersion") > 0;
        o->has_volume = ext.count("KHR_materials_volume") > 0;
        o->has_transmission = ext.count("KHR_materials_transmission") > 0;
        ext_number(ext, "KHR_materials_ior", "ior", &o->ior, where);
        ext_number(ext, "KHR_materials_dispersion", "dispersion", &o->dispersion, where);
        ext_number(ext, "KHR_materials_transmission", "transmissionFactor", &o->transmission, where);
        ext_number(ext, "KHR_materials_volume", "thicknessFactor", &o->thickness, where);
        ext_number(ext, "KHR_materials_volume", "attenuationDistance", &o->attenuation_distance,
                   where);
        const tinygltf::Value *c = ext_member(ext, "KHR_materials_volume", "attenuationColor");
        if (c) {
            if (!c->IsArray() || c->ArrayLen() != 3)
                fail("%s: attenuationColor is not an array of 3 numbers", where);
            for (int k = 0; k < 3; k++) {
                if (!c->Get(k).IsNumber())
                    fail("%s: attenuationColor is not an array of 3 numbers", where);
                o->attenuation_color[k] = finite_or_fail(c->Get(k).GetNumberAsDouble(), where);
            }
        }
    }
}

void Loader::walk(int node, const Mat4 &parent, int depth)
{
    if (node < 0 || (size_t)node >= m.nodes.size())
        fail("node index %d does not exist", node);
    if (depth > kMaxNodeDepth)
        fail("node hierarchy deeper than %d", kMaxNodeDepth);
    if (on_stack[node])
        fail("nodes[%d] is its own ancestor (a cycle in the node hierarchy)", node);
    if (++instances > kMaxInstances)
        fail("more than %ld node instances", kMaxInstances);
    on_stack[node] = 1;
    const tinygltf::Node &n = m.nodes[node];
    Mat4 world = mat_mul(parent, node_local(n, node));
    if (n.mesh >= 0)
        mesh_instance(node, world);
    light(node, world);
    if (n.camera >= 0)
        camera(node, world);
    for (int child : n.children)
        walk(child, world, depth + 1);
    on_stack[node] = 0;
}

void Loader::mesh_instance(int node, const Mat4 &world)
{
    const tinygltf::Node &n = m.nodes[node];
    if ((size_t)n.mesh >= m.meshes.size())
        fail("nodes[%d].mesh %d does not exist", node, n.mesh);
    bool receiver = false;
    if (n.extras.IsObject() && n.extras.Has("caustics_receiver")) {
        const tinygltf::Value &r = n.extras.Get("caustics_receiver");
        receiver = r.IsBool() && r.Get<bool>();
    }
    const tinygltf::Mesh &mesh = m.meshes[n.mesh];
    for (size_t p = 0; p < mesh.primitives.size(); p++)
        primitive(node, n.mesh, (int)p, world, receiver);
}

void Loader::primitive(int node, int mesh, int p, const Mat4 &world, bool receiver)
{
    const tinygltf::Primitive &prim = m.meshes[mesh].primitives[p];
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) {
        doc->skipped_primitive_count++;
        return;
    }
    char what[96];
    snprintf(what, sizeof what, "meshes[%d].primitives[%d]", mesh, p);
    auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end())
        fail("%s has no POSITION attribute", what);
    if (prim.material >= (int)m.materials.size())
        fail("%s.material %d does not exist", what, prim.material);
    AccessorView pv = accessor_view(m, pos_it->second, 3, what);
    if (pv.count > (size_t)kMaxTriangles * 3)
        fail("%s has %zu vertices, more than the limit", what, pv.count);
    size_t index_count = pv.count;
    AccessorView iv{};
    if (prim.indices >= 0) {
        iv = accessor_view(m, prim.indices, 1, what);
        if (iv.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT ||
            iv.component_type == TINYGLTF_COMPONENT_TYPE_BYTE ||
            iv.component_type == TINYGLTF_COMPONENT_TYPE_SHORT)
            fail("%s.indices: componentType must be an unsigned integer", what);
        index_count = iv.count;
    }
    if (index_count % 3 != 0)
        fail("%s: %zu indices do not make whole triangles", what, index_count);
    if ((long)(index_count / 3) > kMaxTriangles - triangles)
        fail("more than %ld triangles in the scene", kMaxTriangles);
    triangles += (long)(index_count / 3);

    gltf_doc_primitive o{};
    copy_name(o.name, sizeof o.name, m.nodes[node].name.empty() ? "mesh " + std::to_string(mesh)
                                                                : m.nodes[node].name);
    o.node = node;
    o.mesh = mesh;
    o.material = prim.material;
    o.receiver = receiver;
    o.position_count = (int)pv.count;
    o.triangle_count = (int)(index_count / 3);
    prims.push_back(o); // owned by prims from here on, so an exception below frees nothing twice
    gltf_doc_primitive &out = prims.back();
    out.positions = (double *)malloc(pv.count * 3 * sizeof(double));
    out.indices = (int *)malloc((index_count ? index_count : 1) * sizeof(int));
    if (!out.positions || !out.indices)
        throw std::bad_alloc();
    for (size_t v = 0; v < pv.count; v++) {
        const unsigned char *e = pv.base + v * pv.stride;
        double x[3];
        for (int k = 0; k < 3; k++)
            x[k] = read_component(e + k * component_size(pv.component_type), pv.component_type,
                                  pv.normalized);
        for (int row = 0; row < 3; row++) {
            double w = world.m[12 + row];
            for (int k = 0; k < 3; k++)
                w += world.m[k * 4 + row] * x[k];
            if (!std::isfinite(w))
                fail("%s: POSITION %zu is not finite", what, v);
            out.positions[v * 3 + row] = w;
        }
    }
    for (size_t i = 0; i < index_count; i++) {
        double idx = prim.indices >= 0
                         ? read_component(iv.base + i * iv.stride, iv.component_type, false)
                         : (double)i;
        if (idx >= (double)pv.count)
            fail("%s: index %.0f at position %zu is out of range (%zu vertices)", what, idx, i,
                 pv.count);
        out.indices[i] = (int)idx;
    }
}

void Loader::light(int node, const Mat4 &world)
{
    const tinygltf::Value *v = ext_member(m.nodes[node].extensions, "KHR_lights_punctual", "light");
    if (!v)
        return;
    if (!v->IsInt() || v->Get<int>() < 0 || (size_t)v->Get<int>() >= m.lights.size())
        fail("nodes[%d].extensions.KHR_lights_punctual.light does not name a light", node);
    const tinygltf::Light &l = m.lights[v->Get<int>()];
    gltf_doc_light o{};
    copy_name(o.name, sizeof o.name, l.name);
    if (l.type == "directional")
        o.type = GLTF_LIGHT_DIRECTIONAL;
    else if (l.type == "point")
        o.type = GLTF_LIGHT_POINT;
    else if (l.type == "spot")
        o.type = GLTF_LIGHT_SPOT;
    else
        fail("lights[%d].type '%.40s' is not directional, point or spot", v->Get<int>(),
             l.type.c_str());
    o.color[0] = o.color[1] = o.color[2] = 1.0;
    if (l.color.size() == 3)
        for (int k = 0; k < 3; k++)
            o.color[k] = finite_or_fail(l.color[k], "light color");
    o.intensity = finite_or_fail(l.intensity, "light intensity");
    o.range = finite_or_fail(l.range, "light range");
    o.inner_cone = finite_or_fail(l.spot.innerConeAngle, "spot innerConeAngle");
    o.outer_cone = finite_or_fail(l.spot.outerConeAngle, "spot outerConeAngle");
    if (o.intensity < 0 || o.color[0] < 0 || o.color[1] < 0 || o.color[2] < 0)
        fail("lights[%d]: negative colour or intensity", v->Get<int>());
    memcpy(o.world, world.m, sizeof o.world);
    lights.push_back(o);
}

void Loader::camera(int node, const Mat4 &world)
{
    int c = m.nodes[node].camera;
    if ((size_t)c >= m.cameras.size())
        fail("nodes[%d].camera %d does not exist", node, c);
    const tinygltf::Camera &cam = m.cameras[c];
    gltf_doc_camera o{};
    copy_name(o.name, sizeof o.name, cam.name);
    o.perspective = cam.type != "orthographic";
    o.yfov = finite_or_fail(cam.perspective.yfov, "camera yfov");
    o.aspect_ratio = finite_or_fail(cam.perspective.aspectRatio, "camera aspectRatio");
    o.znear = finite_or_fail(o.perspective ? cam.perspective.znear : cam.orthographic.znear, "znear");
    o.zfar = finite_or_fail(o.perspective ? cam.perspective.zfar : cam.orthographic.zfar, "zfar");
    o.xmag = finite_or_fail(cam.orthographic.xmag, "camera xmag");
    o.ymag = finite_or_fail(cam.orthographic.ymag, "camera ymag");
    memcpy(o.world, world.m, sizeof o.world);
    cameras.push_back(o);
}

template <typename T> T *copy_out(const std::vector<T> &v)
{
    T *p = (T *)calloc(v.size() ? v.size() : 1, sizeof(T));
    if (!p)
        throw std::bad_alloc();
    if (!v.empty())
        memcpy(p, v.data(), v.size() * sizeof(T));
    return p;
}

void load_bytes(const std::vector<unsigned char> &bytes, const std::string &base, gltf_doc *doc)
{
    std::string err, warn;
    if (bytes.empty())
        fail("the file is empty");
    tinygltf::TinyGLTF gltf;
    gltf.SetImageLoader(skip_image, nullptr);
    gltf.SetFsCallbacks(tinygltf::FsCallbacks{fs_exists, fs_expand, fs_read, fs_write, nullptr});
    tinygltf::Model model;
    bool ok;
    if (is_glb(bytes)) {
        check_glb(bytes);
        ok = gltf.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                       (unsigned int)bytes.size(), base);
    } else {
        std::string text(bytes.begin(), bytes.end());
        ok = gltf.LoadASCIIFromString(&model, &err, &warn, text.c_str(),
                                      (unsigned int)text.size(), base);
    }
    if (!ok) {
        size_t nl = err.find_first_of("\r\n");
        fail("%.300s", (nl == std::string::npos ? err : err.substr(0, nl)).c_str());
    }
    check_required_extensions(model);

    Loader l{model, doc, {}, {}, {}, 0, 0, std::vector<char>(model.nodes.size(), 0)};
    try {
        l.materials();
        std::vector<int> roots;
        if (!model.scenes.empty()) {
            int s = model.defaultScene >= 0 ? model.defaultScene : 0;
            if ((size_t)s >= model.scenes.size())
                fail("scene %d does not exist", s);
            roots = model.scenes[s].nodes;
        } else {
            // No scene: every node that is nobody's child is a root.
            std::vector<char> is_child(model.nodes.size(), 0);
            for (const tinygltf::Node &n : model.nodes)
                for (int c : n.children)
                    if (c >= 0 && (size_t)c < model.nodes.size())
                        is_child[c] = 1;
            for (size_t i = 0; i < model.nodes.size(); i++)
                if (!is_child[i])
                    roots.push_back((int)i);
        }
        for (int r : roots)
            l.walk(r, mat_identity(), 0);
        doc->lights = copy_out(l.lights);
        doc->light_count = (int)l.lights.size();
        doc->cameras = copy_out(l.cameras);
        doc->camera_count = (int)l.cameras.size();
        // Last: from here on doc owns the primitives' arrays, and nothing can throw.
        doc->primitives = copy_out(l.prims);
        doc->primitive_count = (int)l.prims.size();
    } catch (...) {
        for (gltf_doc_primitive &p : l.prims) {
            free(p.positions);
            free(p.indices);
        }
        throw;
    }
}

void load_file(const char *path, gltf_doc *doc)
{
    std::vector<unsigned char> bytes;
    std::string err;
    if (!read_file_limited(&bytes, &err, path))
        throw LoadError{err};
    load_bytes(bytes, dir_of(path), doc);
}

// One error path for both entry points: every exception becomes a one-line diagnostic.
template <typename F> cx_status guarded(const char *name, gltf_doc *doc, cx_diag *d, F &&body)
{
    *doc = gltf_doc{};
    try {
        body();
        return CX_OK;
    } catch (const LoadError &e) {
        gltf_doc_free(doc);
        return diag_fail(d, CX_INPUT, "%s: %s", name, e.message.c_str());
    } catch (const std::bad_alloc &) {
        gltf_doc_free(doc);
        return diag_fail(d, CX_RUNTIME, "%s: out of memory while loading", name);
    } catch (const std::exception &e) {
        gltf_doc_free(doc);
        return diag_fail(d, CX_INPUT, "%s: invalid glTF (%s)", name, e.what());
    } catch (...) {
        gltf_doc_free(doc);
        return diag_fail(d, CX_INPUT, "%s: invalid glTF", name);
    }
}

} // namespace

extern "C" cx_status gltf_doc_load(const char *path, gltf_doc *doc, cx_diag *d)
{
    return guarded(path, doc, d, [&] { load_file(path, doc); });
}

extern "C" cx_status gltf_doc_load_memory(const void *bytes, size_t size, const char *name,
                                          gltf_doc *doc, cx_diag *d)
{
    return guarded(name, doc, d, [&] {
        if (size > kMaxFileBytes)
            fail("larger than the 512 MiB limit");
        const unsigned char *b = static_cast<const unsigned char *>(bytes);
        load_bytes(std::vector<unsigned char>(b, b + size), ".", doc);
    });
}

extern "C" void gltf_doc_free(gltf_doc *doc)
{
    if (doc->primitives)
        for (int i = 0; i < doc->primitive_count; i++) {
            free(doc->primitives[i].positions);
            free(doc->primitives[i].indices);
        }
    free(doc->primitives);
    free(doc->materials);
    free(doc->lights);
    free(doc->cameras);
    *doc = gltf_doc{};
}
