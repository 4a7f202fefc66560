// Schema and types (glTF 2.0 JSON schema, the core objects and the extensions we know), written
// as tables: each object kind lists its properties with their type, bounds, enums and whether
// they are required; one walker checks any JSON value against its table.
#include <cmath>
#include <limits>
#include <set>

#include "validate_internal.h"
#include "verve/gl_asset_gen/validate/validate.h"

namespace verve::gl_asset_gen::validation {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

enum class T : std::uint8_t { Any, Bool, Int, Num, Str, Obj, Arr, Map };

struct Spec;

struct Prop {
    std::string_view name;
    T type = T::Any;
    bool required = false;
    const Spec* obj = nullptr;  // T::Obj, or the element of an array of objects
    T item = T::Any;            // element type of T::Arr, value type of T::Map
    double min = -kInf, max = kInf;
    bool exclusive_min = false;
    std::size_t min_items = 0;                // arrays and maps
    std::size_t length = 0;                   // an exact array length (0: any)
    std::vector<std::string_view> strings{};  // allowed string values (VALUE_NOT_IN_LIST)
    std::vector<long> ints{};                 // allowed integer values
    bool unique = false;
    std::string_view depends{};  // UNSATISFIED_DEPENDENCY: this property needs that one
    long multiple_of = 0;
    bool version_pattern = false;  // ^([0-9]+)\.([0-9]+)$
    bool per_element = false;      // a root collection: a non-object element is TYPE_MISMATCH at itself
};

struct Spec {
    std::string_view location;  // where extensions may sit: "material", "textureInfo", ...
    std::vector<Prop> props;
};

// ---- the core objects -------------------------------------------------------------------------
const std::vector<std::string_view> kAccessorTypes{"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"};

const Spec kTextureInfo{
    "textureInfo",
    {{.name = "index", .type = T::Int, .required = true, .min = 0}, {.name = "texCoord", .type = T::Int, .min = 0}}};
const Spec kNormalTextureInfo{"textureInfo",
                              {{.name = "index", .type = T::Int, .required = true, .min = 0},
                               {.name = "texCoord", .type = T::Int, .min = 0},
                               {.name = "scale", .type = T::Num}}};
const Spec kOcclusionTextureInfo{"textureInfo",
                                 {{.name = "index", .type = T::Int, .required = true, .min = 0},
                                  {.name = "texCoord", .type = T::Int, .min = 0},
                                  {.name = "strength", .type = T::Num, .min = 0, .max = 1}}};
const Spec kAsset{"asset",
                  {{.name = "copyright", .type = T::Str},
                   {.name = "generator", .type = T::Str},
                   {.name = "version", .type = T::Str, .required = true, .version_pattern = true},
                   {.name = "minVersion", .type = T::Str, .version_pattern = true}}};
const Spec kBuffer{"buffer",
                   {{.name = "uri", .type = T::Str},
                    {.name = "byteLength", .type = T::Int, .required = true, .min = 1},
                    {.name = "name", .type = T::Str}}};
const Spec kBufferView{"bufferView",
                       {{.name = "buffer", .type = T::Int, .required = true, .min = 0},
                        {.name = "byteOffset", .type = T::Int, .min = 0},
                        {.name = "byteLength", .type = T::Int, .required = true, .min = 1},
                        {.name = "byteStride", .type = T::Int, .min = 4, .max = 252, .multiple_of = 4},
                        {.name = "target", .type = T::Int, .ints = {34962, 34963}},
                        {.name = "name", .type = T::Str}}};
const Spec kSparseIndices{"sparseIndices",
                          {{.name = "bufferView", .type = T::Int, .required = true, .min = 0},
                           {.name = "byteOffset", .type = T::Int, .min = 0},
                           {.name = "componentType", .type = T::Int, .required = true, .ints = {5121, 5123, 5125}}}};
const Spec kSparseValues{"sparseValues",
                         {{.name = "bufferView", .type = T::Int, .required = true, .min = 0},
                          {.name = "byteOffset", .type = T::Int, .min = 0}}};
const Spec kSparse{"sparse",
                   {{.name = "count", .type = T::Int, .required = true, .min = 1},
                    {.name = "indices", .type = T::Obj, .required = true, .obj = &kSparseIndices},
                    {.name = "values", .type = T::Obj, .required = true, .obj = &kSparseValues}}};
const Spec kAccessor{
    "accessor",
    {{.name = "bufferView", .type = T::Int, .min = 0},
     {.name = "byteOffset", .type = T::Int, .min = 0, .depends = "bufferView"},
     {.name = "componentType", .type = T::Int, .required = true, .ints = {5120, 5121, 5122, 5123, 5125, 5126}},
     {.name = "normalized", .type = T::Bool},
     {.name = "count", .type = T::Int, .required = true, .min = 1},
     {.name = "type", .type = T::Str, .required = true, .strings = kAccessorTypes},
     {.name = "max", .type = T::Arr, .item = T::Num, .min_items = 1},
     {.name = "min", .type = T::Arr, .item = T::Num, .min_items = 1},
     {.name = "sparse", .type = T::Obj, .obj = &kSparse},
     {.name = "name", .type = T::Str}}};
const Spec kChannelTarget{
    "channelTarget",
    {{.name = "node", .type = T::Int, .min = 0},
     {.name = "path", .type = T::Str, .required = true, .strings = {"translation", "rotation", "scale", "weights"}}}};
const Spec kChannel{"channel",
                    {{.name = "sampler", .type = T::Int, .required = true, .min = 0},
                     {.name = "target", .type = T::Obj, .required = true, .obj = &kChannelTarget}}};
const Spec kAnimationSampler{"animationSampler",
                             {{.name = "input", .type = T::Int, .required = true, .min = 0},
                              {.name = "interpolation", .type = T::Str, .strings = {"LINEAR", "STEP", "CUBICSPLINE"}},
                              {.name = "output", .type = T::Int, .required = true, .min = 0}}};
const Spec kAnimation{
    "animation",
    {{.name = "channels", .type = T::Arr, .required = true, .obj = &kChannel, .item = T::Obj, .min_items = 1},
     {.name = "samplers", .type = T::Arr, .required = true, .obj = &kAnimationSampler, .item = T::Obj, .min_items = 1},
     {.name = "name", .type = T::Str}}};
const Spec kOrthographic{"orthographic",
                         {{.name = "xmag", .type = T::Num, .required = true},
                          {.name = "ymag", .type = T::Num, .required = true},
                          {.name = "zfar", .type = T::Num, .required = true, .min = 0, .exclusive_min = true},
                          {.name = "znear", .type = T::Num, .required = true, .min = 0}}};
const Spec kPerspective{"perspective",
                        {{.name = "aspectRatio", .type = T::Num, .min = 0, .exclusive_min = true},
                         {.name = "yfov", .type = T::Num, .required = true, .min = 0, .exclusive_min = true},
                         {.name = "zfar", .type = T::Num, .min = 0, .exclusive_min = true},
                         {.name = "znear", .type = T::Num, .required = true, .min = 0, .exclusive_min = true}}};
const Spec kCamera{"camera",
                   {{.name = "orthographic", .type = T::Obj, .obj = &kOrthographic},
                    {.name = "perspective", .type = T::Obj, .obj = &kPerspective},
                    {.name = "type", .type = T::Str, .required = true, .strings = {"perspective", "orthographic"}},
                    {.name = "name", .type = T::Str}}};
const Spec kImage{"image",
                  {{.name = "uri", .type = T::Str},
                   {.name = "mimeType", .type = T::Str, .strings = {"image/jpeg", "image/png"}},
                   {.name = "bufferView", .type = T::Int, .min = 0, .depends = "mimeType"},
                   {.name = "name", .type = T::Str}}};
const Spec kPbr{"pbrMetallicRoughness",
                {{.name = "baseColorFactor", .type = T::Arr, .item = T::Num, .min = 0, .max = 1, .length = 4},
                 {.name = "baseColorTexture", .type = T::Obj, .obj = &kTextureInfo},
                 {.name = "metallicFactor", .type = T::Num, .min = 0, .max = 1},
                 {.name = "roughnessFactor", .type = T::Num, .min = 0, .max = 1},
                 {.name = "metallicRoughnessTexture", .type = T::Obj, .obj = &kTextureInfo}}};
const Spec kMaterial{"material",
                     {{.name = "name", .type = T::Str},
                      {.name = "pbrMetallicRoughness", .type = T::Obj, .obj = &kPbr},
                      {.name = "normalTexture", .type = T::Obj, .obj = &kNormalTextureInfo},
                      {.name = "occlusionTexture", .type = T::Obj, .obj = &kOcclusionTextureInfo},
                      {.name = "emissiveTexture", .type = T::Obj, .obj = &kTextureInfo},
                      {.name = "emissiveFactor", .type = T::Arr, .item = T::Num, .min = 0, .max = 1, .length = 3},
                      {.name = "alphaMode", .type = T::Str, .strings = {"OPAQUE", "MASK", "BLEND"}},
                      {.name = "alphaCutoff", .type = T::Num, .min = 0},
                      {.name = "doubleSided", .type = T::Bool}}};
const Spec kPrimitive{"primitive",
                      {{.name = "attributes", .type = T::Map, .required = true, .item = T::Int, .min_items = 1},
                       {.name = "indices", .type = T::Int, .min = 0},
                       {.name = "material", .type = T::Int, .min = 0},
                       {.name = "mode", .type = T::Int, .ints = {0, 1, 2, 3, 4, 5, 6}},
                       {.name = "targets", .type = T::Arr, .item = T::Map, .min_items = 1}}};
const Spec kMesh{
    "mesh",
    {{.name = "primitives", .type = T::Arr, .required = true, .obj = &kPrimitive, .item = T::Obj, .min_items = 1},
     {.name = "weights", .type = T::Arr, .item = T::Num, .min_items = 1},
     {.name = "name", .type = T::Str}}};
const Spec kNode{"node",
                 {{.name = "camera", .type = T::Int, .min = 0},
                  {.name = "children", .type = T::Arr, .item = T::Int, .min = 0, .min_items = 1, .unique = true},
                  {.name = "skin", .type = T::Int, .min = 0, .depends = "mesh"},
                  {.name = "matrix", .type = T::Arr, .item = T::Num, .length = 16},
                  {.name = "mesh", .type = T::Int, .min = 0},
                  {.name = "rotation", .type = T::Arr, .item = T::Num, .min = -1, .max = 1, .length = 4},
                  {.name = "scale", .type = T::Arr, .item = T::Num, .length = 3},
                  {.name = "translation", .type = T::Arr, .item = T::Num, .length = 3},
                  {.name = "weights", .type = T::Arr, .item = T::Num, .min_items = 1, .depends = "mesh"},
                  {.name = "name", .type = T::Str}}};
const Spec kSampler{"sampler",
                    {{.name = "magFilter", .type = T::Int, .ints = {9728, 9729}},
                     {.name = "minFilter", .type = T::Int, .ints = {9728, 9729, 9984, 9985, 9986, 9987}},
                     {.name = "wrapS", .type = T::Int, .ints = {33071, 33648, 10497}},
                     {.name = "wrapT", .type = T::Int, .ints = {33071, 33648, 10497}},
                     {.name = "name", .type = T::Str}}};
const Spec kScene{"scene",
                  {{.name = "nodes", .type = T::Arr, .item = T::Int, .min = 0, .min_items = 1, .unique = true},
                   {.name = "name", .type = T::Str}}};
const Spec kSkin{
    "skin",
    {{.name = "inverseBindMatrices", .type = T::Int, .min = 0},
     {.name = "skeleton", .type = T::Int, .min = 0},
     {.name = "joints", .type = T::Arr, .required = true, .item = T::Int, .min = 0, .min_items = 1, .unique = true},
     {.name = "name", .type = T::Str}}};
const Spec kTexture{"texture",
                    {{.name = "sampler", .type = T::Int, .min = 0},
                     {.name = "source", .type = T::Int, .min = 0},
                     {.name = "name", .type = T::Str}}};

Prop collection(std::string_view name, const Spec* spec) {
    return {.name = name, .type = T::Arr, .obj = spec, .item = T::Obj, .min_items = 1, .per_element = true};
}

const Spec kRoot{"root",
                 {{.name = "asset", .type = T::Obj, .required = true, .obj = &kAsset},
                  {.name = "extensionsUsed", .type = T::Arr, .item = T::Str, .min_items = 1, .unique = true},
                  {.name = "extensionsRequired",
                   .type = T::Arr,
                   .item = T::Str,
                   .min_items = 1,
                   .unique = true,
                   .depends = "extensionsUsed"},
                  collection("accessors", &kAccessor),
                  collection("animations", &kAnimation),
                  collection("buffers", &kBuffer),
                  collection("bufferViews", &kBufferView),
                  collection("cameras", &kCamera),
                  collection("images", &kImage),
                  collection("materials", &kMaterial),
                  collection("meshes", &kMesh),
                  collection("nodes", &kNode),
                  collection("samplers", &kSampler),
                  {.name = "scene", .type = T::Int, .min = 0},
                  collection("scenes", &kScene),
                  collection("skins", &kSkin),
                  collection("textures", &kTexture)}};

// ---- the extensions we know -------------------------------------------------------------------
const Spec kTextureTransform{"KHR_texture_transform",
                             {{.name = "offset", .type = T::Arr, .item = T::Num, .length = 2},
                              {.name = "rotation", .type = T::Num},
                              {.name = "scale", .type = T::Arr, .item = T::Num, .length = 2},
                              {.name = "texCoord", .type = T::Int, .min = 0}}};
const Spec kEmissiveStrength{"", {{.name = "emissiveStrength", .type = T::Num, .min = 0}}};
const Spec kIor{"", {{.name = "ior", .type = T::Num}}};  // 0 or >= 1: checked by hand
const Spec kSpecular{"",
                     {{.name = "specularFactor", .type = T::Num, .min = 0, .max = 1},
                      {.name = "specularTexture", .type = T::Obj, .obj = &kTextureInfo},
                      {.name = "specularColorFactor", .type = T::Arr, .item = T::Num, .min = 0, .length = 3},
                      {.name = "specularColorTexture", .type = T::Obj, .obj = &kTextureInfo}}};
const Spec kVolume{"",
                   {{.name = "thicknessFactor", .type = T::Num, .min = 0},
                    {.name = "thicknessTexture", .type = T::Obj, .obj = &kTextureInfo},
                    {.name = "attenuationDistance", .type = T::Num, .min = 0, .exclusive_min = true},
                    {.name = "attenuationColor", .type = T::Arr, .item = T::Num, .min = 0, .max = 1, .length = 3}}};
const Spec kAnisotropy{"",
                       {{.name = "anisotropyStrength", .type = T::Num, .min = 0, .max = 1},
                        {.name = "anisotropyRotation", .type = T::Num},
                        {.name = "anisotropyTexture", .type = T::Obj, .obj = &kTextureInfo}}};
const Spec kDispersion{"", {{.name = "dispersion", .type = T::Num, .min = 0}}};
const Spec kTransmission{"",
                         {{.name = "transmissionFactor", .type = T::Num, .min = 0, .max = 1},
                          {.name = "transmissionTexture", .type = T::Obj, .obj = &kTextureInfo}}};
const Spec kClearcoat{"",
                      {{.name = "clearcoatFactor", .type = T::Num, .min = 0, .max = 1},
                       {.name = "clearcoatTexture", .type = T::Obj, .obj = &kTextureInfo},
                       {.name = "clearcoatRoughnessFactor", .type = T::Num, .min = 0, .max = 1},
                       {.name = "clearcoatRoughnessTexture", .type = T::Obj, .obj = &kTextureInfo},
                       {.name = "clearcoatNormalTexture", .type = T::Obj, .obj = &kNormalTextureInfo}}};
const Spec kSheen{"",
                  {{.name = "sheenColorFactor", .type = T::Arr, .item = T::Num, .min = 0, .max = 1, .length = 3},
                   {.name = "sheenColorTexture", .type = T::Obj, .obj = &kTextureInfo},
                   {.name = "sheenRoughnessFactor", .type = T::Num, .min = 0, .max = 1},
                   {.name = "sheenRoughnessTexture", .type = T::Obj, .obj = &kTextureInfo}}};
const Spec kIridescence{"",
                        {{.name = "iridescenceFactor", .type = T::Num, .min = 0, .max = 1},
                         {.name = "iridescenceTexture", .type = T::Obj, .obj = &kTextureInfo},
                         {.name = "iridescenceIor", .type = T::Num, .min = 1},
                         {.name = "iridescenceThicknessMinimum", .type = T::Num, .min = 0},
                         {.name = "iridescenceThicknessMaximum", .type = T::Num, .min = 0},
                         {.name = "iridescenceThicknessTexture", .type = T::Obj, .obj = &kTextureInfo}}};
const Spec kUnlit{"", {}};
const Spec kSpecGloss{"",
                      {{.name = "diffuseFactor", .type = T::Arr, .item = T::Num, .min = 0, .max = 1, .length = 4},
                       {.name = "diffuseTexture", .type = T::Obj, .obj = &kTextureInfo},
                       {.name = "specularFactor", .type = T::Arr, .item = T::Num, .min = 0, .max = 1, .length = 3},
                       {.name = "glossinessFactor", .type = T::Num, .min = 0, .max = 1},
                       {.name = "specularGlossinessTexture", .type = T::Obj, .obj = &kTextureInfo}}};
const Spec kSpot{"",
                 {{.name = "innerConeAngle", .type = T::Num, .min = 0, .max = kPi / 2},
                  {.name = "outerConeAngle", .type = T::Num, .min = 0, .max = kPi / 2, .exclusive_min = true}}};
const Spec kLight{"light",
                  {{.name = "color", .type = T::Arr, .item = T::Num, .min = 0, .max = 1, .length = 3},
                   {.name = "intensity", .type = T::Num, .min = 0},
                   {.name = "spot", .type = T::Obj, .obj = &kSpot},
                   {.name = "type", .type = T::Str, .required = true, .strings = {"directional", "point", "spot"}},
                   {.name = "range", .type = T::Num, .min = 0, .exclusive_min = true},
                   {.name = "name", .type = T::Str}}};
const Spec kLightsRoot{
    "", {{.name = "lights", .type = T::Arr, .required = true, .obj = &kLight, .item = T::Obj, .min_items = 1}}};
const Spec kLightsNode{"", {{.name = "light", .type = T::Int, .required = true, .min = 0}}};
const Spec kVariant{"variant", {{.name = "name", .type = T::Str, .required = true}}};
const Spec kVariantsRoot{
    "", {{.name = "variants", .type = T::Arr, .required = true, .obj = &kVariant, .item = T::Obj, .min_items = 1}}};
const Spec kMapping{"mapping",
                    {{.name = "variants", .type = T::Arr, .required = true, .item = T::Int, .min = 0, .min_items = 1},
                     {.name = "material", .type = T::Int, .required = true, .min = 0},
                     {.name = "name", .type = T::Str}}};
const Spec kVariantsPrimitive{
    "", {{.name = "mappings", .type = T::Arr, .required = true, .obj = &kMapping, .item = T::Obj, .min_items = 1}}};
const Spec kTextureSource{"", {{.name = "source", .type = T::Int, .min = 0}}};
const Spec kVisibility{"", {{.name = "visible", .type = T::Bool}}};
const Spec kAnimationPointer{"", {{.name = "pointer", .type = T::Str, .required = true}}};
const Spec kInstancing{"", {{.name = "attributes", .type = T::Map, .required = true, .item = T::Int, .min_items = 1}}};
const Spec kDraco{"",
                  {{.name = "bufferView", .type = T::Int, .required = true, .min = 0},
                   {.name = "attributes", .type = T::Map, .required = true, .item = T::Int}}};
const Spec kMeshoptView{
    "",
    {{.name = "buffer", .type = T::Int, .required = true, .min = 0},
     {.name = "byteOffset", .type = T::Int, .min = 0},
     {.name = "byteLength", .type = T::Int, .required = true, .min = 1},
     {.name = "byteStride", .type = T::Int, .required = true, .min = 1},
     {.name = "count", .type = T::Int, .required = true, .min = 1},
     {.name = "mode", .type = T::Str, .required = true, .strings = {"ATTRIBUTES", "TRIANGLES", "INDICES"}},
     {.name = "filter", .type = T::Str, .strings = {"NONE", "OCTAHEDRAL", "QUATERNION", "EXPONENTIAL", "COLOR"}}}};
const Spec kMeshoptBuffer{"", {{.name = "fallback", .type = T::Bool}}};
const Spec kNoProperties{"", {}};

struct KnownExtension {
    std::string_view name;
    std::string_view location;
    const Spec* spec;
};

const std::vector<KnownExtension> kExtensions{
    {"KHR_texture_transform", "textureInfo", &kTextureTransform},
    {"KHR_materials_emissive_strength", "material", &kEmissiveStrength},
    {"KHR_materials_ior", "material", &kIor},
    {"KHR_materials_specular", "material", &kSpecular},
    {"KHR_materials_volume", "material", &kVolume},
    {"KHR_materials_anisotropy", "material", &kAnisotropy},
    {"KHR_materials_dispersion", "material", &kDispersion},
    {"KHR_materials_transmission", "material", &kTransmission},
    {"KHR_materials_clearcoat", "material", &kClearcoat},
    {"KHR_materials_sheen", "material", &kSheen},
    {"KHR_materials_iridescence", "material", &kIridescence},
    {"KHR_materials_unlit", "material", &kUnlit},
    {"KHR_materials_pbrSpecularGlossiness", "material", &kSpecGloss},
    {"KHR_lights_punctual", "root", &kLightsRoot},
    {"KHR_lights_punctual", "node", &kLightsNode},
    {"KHR_materials_variants", "root", &kVariantsRoot},
    {"KHR_materials_variants", "primitive", &kVariantsPrimitive},
    {"EXT_texture_webp", "texture", &kTextureSource},
    {"KHR_texture_basisu", "texture", &kTextureSource},
    {"EXT_texture_avif", "texture", &kTextureSource},
    {"KHR_node_visibility", "node", &kVisibility},
    {"KHR_animation_pointer", "channelTarget", &kAnimationPointer},
    {"EXT_mesh_gpu_instancing", "node", &kInstancing},
    {"KHR_draco_mesh_compression", "primitive", &kDraco},
    {"EXT_meshopt_compression", "bufferView", &kMeshoptView},
    {"EXT_meshopt_compression", "buffer", &kMeshoptBuffer},
    {"KHR_meshopt_compression", "bufferView", &kMeshoptView},
    {"KHR_meshopt_compression", "buffer", &kMeshoptBuffer},
    {"KHR_mesh_quantization", "", &kNoProperties},  // declared only, never an object
};

std::string number_text(double d) {
    if (std::isnan(d)) return "NaN";
    if (std::isinf(d)) return d > 0 ? "Infinity" : "-Infinity";
    if (std::floor(d) == d && std::fabs(d) < 1e15) return std::to_string(static_cast<long long>(d));
    std::string s = std::to_string(d);
    while (!s.empty() && s.back() == '0') s.pop_back();
    return s;
}

const char* type_name(T t) {
    switch (t) {
        case T::Bool: return "boolean";
        case T::Int: return "integer";
        case T::Num: return "number";
        case T::Str: return "string";
        case T::Obj:
        case T::Map: return "object";
        case T::Arr: return "array";
        case T::Any: return "any";
    }
    return "any";
}

bool is_type(const json& v, T t) {
    switch (t) {
        case T::Bool: return v.is_boolean();
        case T::Int:
            return v.is_number_integer() || (v.is_number_float() && std::isfinite(v.get<double>()) &&
                                             std::floor(v.get<double>()) == v.get<double>());
        case T::Num: return v.is_number();
        case T::Str: return v.is_string();
        case T::Obj:
        case T::Map: return v.is_object();
        case T::Arr: return v.is_array();
        case T::Any: return true;
    }
    return true;
}

bool version_like(const std::string& s) {
    const auto dot = s.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == s.size()) return false;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (i != dot && (s[i] < '0' || s[i] > '9')) return false;
    }
    return true;
}

// RFC 6901: empty, or '/'-separated tokens where '~' is only in "~0" and "~1".
bool json_pointer_syntax(const std::string& p) {
    if (p.empty()) return true;
    if (p[0] != '/') return false;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p[i] == '~' && (i + 1 >= p.size() || (p[i + 1] != '0' && p[i + 1] != '1'))) return false;
    }
    return true;
}

// A number the JSON parser could not hold (1e309) reaches the checks as +-DBL_MAX
// (validate_asset.cpp): it counts as infinite.
bool finite(double d) {
    return std::isfinite(d) && std::fabs(d) != std::numeric_limits<double>::max();
}

struct Walker {
    Context& ctx;
    std::set<std::string> declared;  // extensionsUsed

    void type_mismatch(const std::string& p, const json& v, T t) {
        ctx.issues.add("TYPE_MISMATCH", p,
                       "Type mismatch. Property value " + show(v) + " is not a '" + type_name(t) + "'.");
    }

    // A scalar (number, integer, string, boolean) against its property rules.
    void scalar(const std::string& p, const json& v, const Prop& prop, T t) {
        if (!is_type(v, t)) {
            type_mismatch(p, v, t);
            return;
        }
        if (t == T::Num || t == T::Int) {
            const double d = v.get<double>();
            if (!finite(d)) {
                ctx.issues.add("VALUE_NOT_IN_RANGE", p,
                               "Value " + number_text(std::isfinite(d) ? d * 2 : d) + " is out of range.");
                return;
            }
            if (!prop.ints.empty()) {
                bool ok = false;
                for (long i : prop.ints) ok = ok || static_cast<double>(i) == d;
                if (!ok) ctx.issues.add("VALUE_NOT_IN_LIST", p, "Invalid value " + number_text(d) + ".");
                return;
            }
            if (d < prop.min || (prop.exclusive_min && d == prop.min) || d > prop.max) {
                ctx.issues.add("VALUE_NOT_IN_RANGE", p, "Value " + number_text(d) + " is out of range.");
            }
            if (prop.multiple_of != 0 && std::fmod(d, static_cast<double>(prop.multiple_of)) != 0) {
                ctx.issues.add(
                    "VALUE_MULTIPLE_OF", p,
                    "Value " + number_text(d) + " is not a multiple of " + std::to_string(prop.multiple_of) + ".");
            }
        } else if (t == T::Str) {
            const std::string s = v.get<std::string>();
            if (!prop.strings.empty()) {
                bool ok = false;
                for (auto a : prop.strings) ok = ok || a == s;
                // Image formats an extension enables.
                if (prop.name == "mimeType") {
                    ok = ok || (s == "image/webp" && declared.count("EXT_texture_webp")) ||
                         (s == "image/ktx2" && declared.count("KHR_texture_basisu")) ||
                         (s == "image/avif" && declared.count("EXT_texture_avif"));
                }
                if (!ok) {
                    std::string list;
                    for (auto a : prop.strings) list += (list.empty() ? "'" : ", '") + std::string(a) + "'";
                    ctx.issues.add("VALUE_NOT_IN_LIST", p,
                                   "Invalid value '" + s + "'. Valid values are (" + list + ").");
                }
            }
            if (prop.version_pattern && !version_like(s)) {
                ctx.issues.add("PATTERN_MISMATCH", p,
                               "Value '" + s + "' does not match regexp pattern '^([0-9]+)\\.([0-9]+)$'.");
            }
        }
    }

    void value(const std::string& p, const json& v, const Prop& prop) {
        switch (prop.type) {
            case T::Obj:
                if (!v.is_object()) return type_mismatch(p, v, T::Obj);
                object(p, v, *prop.obj);
                return;
            case T::Map: map(p, v, prop.item, prop.min_items); return;
            case T::Arr: array(p, v, prop); return;
            default: scalar(p, v, prop, prop.type);
        }
    }

    void map(const std::string& p, const json& v, T item, std::size_t min_items) {
        if (!v.is_object()) return type_mismatch(p, v, T::Map);
        if (v.empty() && min_items > 0) {
            ctx.issues.add("EMPTY_ENTITY", p, "Entity cannot be empty.");
            return;
        }
        Prop index{.name = "", .type = item, .min = 0};
        for (auto it = v.begin(); it != v.end(); ++it) scalar(child(p, it.key()), it.value(), index, item);
    }

    void array(const std::string& p, const json& v, const Prop& prop) {
        if (!v.is_array()) return type_mismatch(p, v, T::Arr);
        if (v.empty() && prop.min_items > 0) {
            ctx.issues.add("EMPTY_ENTITY", p, "Entity cannot be empty.");
            return;
        }
        if (prop.length != 0 && v.size() != prop.length) {
            ctx.issues.add("ARRAY_LENGTH_NOT_IN_LIST", p,
                           "Invalid array length " + std::to_string(v.size()) + ". Valid lengths are: (" +
                               std::to_string(prop.length) + ").");
            return;
        }
        // The elements so far, by value, for DUPLICATE_ELEMENTS in O(n log n) (a skin's joints
        // can number thousands).
        const auto by_value = [](const json* a, const json* b) { return *a < *b; };
        std::set<const json*, decltype(by_value)> seen(by_value);
        for (std::size_t i = 0; i < v.size(); ++i) {
            const json& e = v[i];
            const std::string ep = child(p, i);
            const bool duplicate = prop.unique && !seen.insert(&e).second;
            if (prop.item == T::Obj || prop.item == T::Map) {
                if (!e.is_object()) {
                    if (prop.per_element) {
                        type_mismatch(ep, e, T::Obj);
                    } else {
                        ctx.issues.add("ARRAY_TYPE_MISMATCH", p,
                                       "Type mismatch. Array element " + show(e) + " is not a 'object'.");
                    }
                    continue;
                }
                if (prop.item == T::Map) {
                    map(ep, e, T::Int, 1);
                } else {
                    object(ep, e, *prop.obj);
                }
                continue;
            }
            if (!is_type(e, prop.item)) {
                ctx.issues.add("ARRAY_TYPE_MISMATCH", p,
                               "Type mismatch. Array element " + show(e) + " is not a '" + type_name(prop.item) + "'.");
                continue;
            }
            scalar(ep, e, prop, prop.item);
            if (duplicate) ctx.issues.add("DUPLICATE_ELEMENTS", ep, "Duplicate element.");
        }
    }

    void extensions(const std::string& p, const json& v, std::string_view location) {
        if (!v.is_object()) return type_mismatch(p, v, T::Obj);
        for (auto it = v.begin(); it != v.end(); ++it) {
            const std::string ep = child(p, it.key());
            const json& ext = it.value();
            if (!declared.count(it.key())) {
                ctx.issues.add("UNDECLARED_EXTENSION", ep, "Extension is not declared in extensionsUsed.");
            }
            bool known = false;
            const Spec* spec = nullptr;
            for (const auto& k : kExtensions) {
                if (k.name != it.key()) continue;
                known = true;
                if (k.location == location) spec = k.spec;
            }
            if (!ext.is_object()) {
                type_mismatch(ep, ext, T::Obj);
                continue;
            }
            if (known && spec == nullptr) {
                ctx.issues.add("UNEXPECTED_EXTENSION_OBJECT", ep, "Unexpected location for this extension.");
                continue;
            }
            if (spec != nullptr) object(ep, ext, *spec);
            if (it.key() == "KHR_materials_ior" && ext.contains("ior") && ext["ior"].is_number()) {
                const double ior = ext["ior"].get<double>();
                if (ior != 0 && ior < 1) {
                    ctx.issues.add("VALUE_NOT_IN_RANGE", child(ep, "ior"),
                                   "Value " + number_text(ior) + " is out of range.");
                }
            }
            if (it.key() == "KHR_lights_punctual" && location == "root") lights(ep, ext);
            if (it.key() == "KHR_animation_pointer" && ext.contains("pointer") && ext["pointer"].is_string()) {
                const std::string ptr = ext["pointer"].get<std::string>();
                if (!json_pointer_syntax(ptr)) {
                    ctx.issues.add("PATTERN_MISMATCH", child(ep, "pointer"),
                                   "Value '" + ptr + "' does not match regexp pattern '^(?:\\/(?:[^/~]|~0|~1)*)*$'.");
                }
            }
        }
    }

    // A spot light needs its "spot" object.
    void lights(const std::string& p, const json& ext) {
        const auto l = ext.find("lights");
        if (l == ext.end() || !l->is_array()) return;
        for (std::size_t i = 0; i < l->size(); ++i) {
            const json& light = (*l)[i];
            if (light.is_object() && get_or(light, "type", json()) == "spot" && !light.contains("spot")) {
                ctx.issues.add("UNDEFINED_PROPERTY", child(child(p, "lights"), i), "Property 'spot' must be defined.");
            }
        }
    }

    void object(const std::string& p, const json& v, const Spec& spec) {
        const std::string here = p.empty() ? "/" : p;
        for (const Prop& prop : spec.props) {
            const auto it = v.find(prop.name);
            if (it == v.end()) {
                if (prop.required) {
                    ctx.issues.add("UNDEFINED_PROPERTY", here,
                                   "Property '" + std::string(prop.name) + "' must be defined.");
                }
                continue;
            }
            value(child(p, prop.name), *it, prop);
            if (!prop.depends.empty() && !v.contains(prop.depends)) {
                ctx.issues.add("UNSATISFIED_DEPENDENCY", child(p, prop.name),
                               "Dependency failed. '" + std::string(prop.depends) + "' must be defined.");
            }
        }
        for (auto it = v.begin(); it != v.end(); ++it) {
            const std::string& key = it.key();
            if (key == "extensions") {
                extensions(child(p, key), it.value(), spec.location);
                continue;
            }
            if (key == "extras") {
                if (!it.value().is_object()) {
                    ctx.issues.add("NON_OBJECT_EXTRAS", child(p, key), "Prefer JSON Objects for extras.");
                }
                continue;
            }
            bool known = false;
            for (const Prop& prop : spec.props) known = known || prop.name == key;
            if (!known) ctx.issues.add("UNEXPECTED_PROPERTY", child(p, key), "Unexpected property.");
        }
        special(p, v, spec);
    }

    // Rules the tables cannot say.
    void special(const std::string& p, const json& v, const Spec& spec) {
        const std::string here = p.empty() ? "/" : p;
        if (&spec == &kImage) {
            const bool view = v.contains("bufferView"), uri = v.contains("uri");
            if (view == uri) {
                ctx.issues.add("ONE_OF_MISMATCH", here,
                               "Exactly one of ('bufferView', 'uri') properties must be defined.");
            }
        } else if (&spec == &kCamera) {
            const bool o = v.contains("orthographic"), ps = v.contains("perspective");
            if (o && ps) {
                ctx.issues.add("ONE_OF_MISMATCH", here,
                               "Exactly one of ('orthographic', 'perspective') properties must be defined.");
            } else if (get_or(v, "type", json()) == "perspective" && !ps) {
                ctx.issues.add("UNDEFINED_PROPERTY", here, "Property 'perspective' must be defined.");
            } else if (get_or(v, "type", json()) == "orthographic" && !o) {
                ctx.issues.add("UNDEFINED_PROPERTY", here, "Property 'orthographic' must be defined.");
            }
            camera(p, v);
        } else if (&spec == &kMaterial) {
            const auto mode = v.find("alphaMode");
            const bool mask = mode != v.end() && *mode == "MASK";
            if (v.contains("alphaCutoff") && !mask) {
                ctx.issues.add("MATERIAL_ALPHA_CUTOFF_INVALID_MODE", child(p, "alphaCutoff"),
                               "Alpha cutoff is supported only for 'MASK' alpha mode.");
            }
        }
    }

    void camera(const std::string& p, const json& v) {
        auto num = [](const json& o, const char* k) -> std::optional<double> {
            const auto it = o.find(k);
            if (it == o.end() || !it->is_number()) return std::nullopt;
            return it->get<double>();
        };
        const auto persp = v.find("perspective");
        if (persp != v.end() && persp->is_object()) {
            const auto zn = num(*persp, "znear"), zf = num(*persp, "zfar");
            if (zn && zf && *zf <= *zn) {
                ctx.issues.add("CAMERA_ZFAR_LEQUAL_ZNEAR", child(p, "perspective"), "zfar must be greater than znear.");
            }
        }
        const auto ortho = v.find("orthographic");
        if (ortho != v.end() && ortho->is_object()) {
            const auto zn = num(*ortho, "znear"), zf = num(*ortho, "zfar");
            if (zn && zf && *zf <= *zn) {
                ctx.issues.add("CAMERA_ZFAR_LEQUAL_ZNEAR", child(p, "orthographic"),
                               "zfar must be greater than znear.");
            }
            for (const char* k : {"xmag", "ymag"}) {
                if (num(*ortho, k) == 0.0) {
                    ctx.issues.add("CAMERA_XMAG_YMAG_ZERO", child(child(p, "orthographic"), k),
                                   "xmag and ymag must not be zero.");
                }
            }
        }
    }
};

}  // namespace

bool known_extension(std::string_view name) {
    for (const auto& k : kExtensions) {
        if (k.name == name) return true;
    }
    return false;
}

void check_schema(Context& ctx) {
    Walker w{ctx, {}};
    if (!ctx.root.is_object()) {
        w.type_mismatch("", ctx.root, T::Obj);
        return;
    }
    const auto used = ctx.root.find("extensionsUsed");
    if (used != ctx.root.end() && used->is_array()) {
        for (const auto& e : *used) {
            if (e.is_string()) w.declared.insert(e.get<std::string>());
        }
    }
    w.object("", ctx.root, kRoot);
}

}  // namespace verve::gl_asset_gen::validation
