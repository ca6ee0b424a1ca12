// The viewer page (scripts/view): two glTF files of a pipeline run side by
// side (default: the standard layout standard.gltf, the adaptive final.gltf),
// each lit by its lightmap as an engine reads it (each material's own
// MOZ_lightmap, one texture per lightmap page: E = intensity × the
// sRGB-decoded texel on TEXCOORD_1; a warp layout looks the lightmap up at
// warp(TEXCOORD_1) first, warp_lookup.glsl), shown as preview shows it:
// back faces of single-sided materials culled (glTF's doubleSided false),
// radiance albedo·E/π, 2×2 samples a pixel, the exposure that maps the 99th
// percentile of luminance to 0.9, sRGB. URL parameters: left, right (files
// of the run), size (pixels per side), camera=ex,ey,ez,tx,ty,tz[,fov],
// exposure (stops over the automatic one), grid=1.
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import { browser_inflate, decode_png } from "/app/png.mjs";

const kWarp = "ADLM_lightmap_warp";
const kGap = 8;  // black pixels between the sides, as preview's side_by_side
const params = new URLSearchParams(location.search);
const status = document.getElementById("status");

// GLTFLoader refuses a file whose extensionsRequired it does not know:
// registering the warp extension by name is what lets it load a warp layout.
class WarpExtension {
  constructor(parser) {
    this.parser = parser;
    this.name = kWarp;
  }
}

async function text(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: ${response.status} ${response.statusText}`);
  return response.text();
}

// The bytes of a glTF image: its file beside the glTF, or its buffer view in a .glb.
async function image_bytes(parser, base, index) {
  const image = parser.json.images[index];
  if (image.bufferView !== undefined) return new Uint8Array(await parser.getDependency("bufferView", image.bufferView));
  const response = await fetch(new URL(image.uri, base));
  if (!response.ok) throw new Error(`${image.uri}: ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

// The warp map as an RG float texture, node (i, j) at texel (i, j), decoded from its 16-bit PNG.
async function warp_texture(parser, base, warp) {
  const source = parser.json.textures[warp.warpTexture.index].source;
  const png = await decode_png(await image_bytes(parser, base, source), browser_inflate);
  if (png.width !== warp.width || png.height !== warp.height || png.depth !== 16)
    throw new Error(`warp map: ${png.width}x${png.height}, ${png.depth} bits; the extension says ${warp.width}x${warp.height}, 16`);
  const nodes = new Float32Array(png.width * png.height * 2);
  for (let i = 0; i < png.width * png.height; ++i) {
    nodes[2 * i] = png.samples[i * png.channels];
    nodes[2 * i + 1] = png.samples[i * png.channels + 1];
  }
  const texture = new THREE.DataTexture(nodes, png.width, png.height, THREE.RGFormat, THREE.FloatType);
  texture.minFilter = texture.magFilter = THREE.NearestFilter;
  texture.needsUpdate = true;
  return texture;
}

// The materials of a page share its warp map: decoded once per texture.
const warp_textures = new WeakMap();
function shared_warp_texture(parser, base, warp) {
  if (!warp_textures.has(parser)) warp_textures.set(parser, new Map());
  const decoded = warp_textures.get(parser);
  const key = warp.warpTexture.index;
  if (!decoded.has(key)) decoded.set(key, warp_texture(parser, base, warp));
  return decoded.get(key);
}

function vertex_shader() {
  return `
    in vec3 position;
    in vec2 uv;
    in vec2 uv1;
    #ifdef USE_COLOR
    in vec3 color;
    #endif
    uniform mat4 modelViewMatrix, projectionMatrix;
    uniform mat3 albedoTransform;
    out vec2 material_uv, lightmap_uv;
    out vec3 vertex_color;
    void main() {
      material_uv = (albedoTransform * vec3(uv, 1.0)).xy;  // affine, so exact when interpolated
      lightmap_uv = uv1;
    #ifdef USE_COLOR
      vertex_color = color;
    #else
      vertex_color = vec3(1.0);
    #endif
      gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
    }`;
}

function fragment_shader(warp_glsl) {
  return `
    precision highp float;
    precision highp int;
    in vec2 material_uv, lightmap_uv;
    in vec3 vertex_color;
    uniform sampler2D lightmap, albedoMap;
    uniform highp sampler2D warpMap;
    uniform float intensity;
    uniform vec3 albedo, emission;
    uniform bool useAlbedoMap, texelGrid;
    out vec4 radiance;
    ${warp_glsl}
    void main() {
    #if defined(EMITTER)
      radiance = vec4(emission, 1.0);
    #elif defined(RECEIVER)
    #ifdef USE_WARP
      vec2 uv = warp_lightmap_uv(warpMap, lightmap_uv);
    #else
      vec2 uv = lightmap_uv;
    #endif
      vec3 irradiance = intensity * texture(lightmap, uv).rgb;  // the sRGB texture decodes in hardware
      vec3 rho = (useAlbedoMap ? albedo * texture(albedoMap, material_uv).rgb : albedo) * vertex_color;
      vec3 L = rho * irradiance / 3.14159265358979;
      vec2 texel = uv * vec2(textureSize(lightmap, 0));
      vec2 border = abs(texel - round(texel));
      if (texelGrid && min(border.x, border.y) < 0.06) L *= 0.25;
      radiance = vec4(L, 1.0);
    #else
      radiance = vec4(0.0, 0.0, 0.0, 1.0);
    #endif
    }`;
}

// KHR_texture_transform as a matrix taking (u, v, 1) to the UV looked up:
// offset · rotation · scale, the composition the extension defines (as
// lm::scene reads it).
function texture_transform(transform = {}) {
  const [ox, oy] = transform.offset ?? [0, 0], [sx, sy] = transform.scale ?? [1, 1];
  const c = Math.cos(transform.rotation ?? 0), s = Math.sin(transform.rotation ?? 0);
  return new THREE.Matrix3().set(c * sx, s * sy, ox, -s * sx, c * sy, oy, 0, 0, 1);
}

const srgb_to_linear = (v) => (v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4);

// The mean linear RGB of a texture's texels, each sRGB-decoded first.
function mean_linear_rgb(image) {
  const canvas = new OffscreenCanvas(image.width, image.height);
  const context = canvas.getContext("2d");
  context.drawImage(image, 0, 0);
  const texels = context.getImageData(0, 0, image.width, image.height).data;
  const sum = [0, 0, 0];
  for (let i = 0; i < texels.length; i += 4) for (let c = 0; c < 3; ++c) sum[c] += srgb_to_linear(texels[i + c] / 255);
  return new THREE.Vector3(...sum).divideScalar(image.width * image.height);
}

// The base colour as preview takes it (lm::material::SurfaceAlbedo):
// baseColorFactor × the texture at TEXCOORD_0 through KHR_texture_transform
// (bilinear in linear light, no mip-maps, wrapped as its sampler says); a
// texture on another set (TEXCOORD_1 is the lightmap's) or on a mesh without
// TEXCOORD_0 gives its mean colour instead. COLOR_0 multiplies in the shader.
async function base_colour(parser, pbr, geometry) {
  const factor = pbr.baseColorFactor ?? [1, 1, 1, 1];
  const colour = { albedo: new THREE.Vector3(factor[0], factor[1], factor[2]), map: null, transform: new THREE.Matrix3() };
  const info = pbr.baseColorTexture;
  if (!info) return colour;
  const transform = info.extensions?.KHR_texture_transform;
  const texcoord = transform?.texCoord ?? info.texCoord ?? 0;
  const map = await parser.getDependency("texture", info.index);
  if (texcoord !== 0 || !geometry.attributes.uv) {
    colour.albedo.multiply(mean_linear_rgb(map.image));
    return colour;
  }
  map.colorSpace = THREE.SRGBColorSpace;
  map.minFilter = map.magFilter = THREE.LinearFilter;
  map.generateMipmaps = false;
  colour.map = map;
  colour.transform = texture_transform(transform);
  return colour;
}

// The viewer's material for one primitive: what preview's shade() computes.
async function lightmapped_material(parser, base, def, geometry, warp_glsl, uniforms_of_all) {
  const strength = def.extensions?.KHR_materials_emissive_strength?.emissiveStrength ?? 1;
  const emission = (def.emissiveFactor ?? [0, 0, 0]).map((e) => e * strength);
  const lightmap = def.extensions?.MOZ_lightmap;
  const uniforms = {
    lightmap: { value: null }, albedoMap: { value: null }, warpMap: { value: null },
    intensity: { value: lightmap?.intensity ?? 1 },
    albedo: { value: new THREE.Vector3() }, albedoTransform: { value: new THREE.Matrix3() },
    emission: { value: new THREE.Vector3(...emission) },
    useAlbedoMap: { value: false }, texelGrid: { value: false },
  };
  const defines = {};
  if (Math.max(...emission) > 0) defines.EMITTER = "";
  else if (lightmap && geometry.attributes.uv1) {
    defines.RECEIVER = "";
    const texture = await parser.getDependency("texture", lightmap.index);
    texture.colorSpace = THREE.SRGBColorSpace;
    uniforms.lightmap.value = texture;
    const colour = await base_colour(parser, def.pbrMetallicRoughness ?? {}, geometry);
    uniforms.albedo.value = colour.albedo;
    uniforms.albedoMap.value = colour.map;
    uniforms.useAlbedoMap.value = colour.map !== null;
    uniforms.albedoTransform.value = colour.transform;
    if (geometry.attributes.color) defines.USE_COLOR = "";
    const warp = lightmap.extensions?.[kWarp];
    if (warp) {
      defines.USE_WARP = "";
      uniforms.warpMap.value = await shared_warp_texture(parser, base, warp);
    }
  }
  uniforms_of_all.push(uniforms);
  return new THREE.RawShaderMaterial({
    // glTF: a single-sided material's back faces are culled (an emitter
    // panel facing down is unseen from above, as in preview).
    glslVersion: THREE.GLSL3, defines, uniforms, side: def.doubleSided ? THREE.DoubleSide : THREE.FrontSide,
    vertexShader: vertex_shader(), fragmentShader: fragment_shader(warp_glsl),
  });
}

async function load_side(file, warp_glsl) {
  const url = new URL(`/out/${file}`, location.href);
  const loader = new GLTFLoader();
  loader.register((parser) => new WarpExtension(parser));
  const gltf = await loader.loadAsync(url.href);
  const uniforms = [];
  const meshes = [];
  gltf.scene.traverse((object) => object.isMesh && meshes.push(object));
  for (const mesh of meshes) {
    const where = gltf.parser.associations.get(mesh);
    const primitive = gltf.parser.json.meshes[where.meshes].primitives[where.primitives ?? 0];
    const def = gltf.parser.json.materials?.[primitive.material] ?? {};
    mesh.material = await lightmapped_material(gltf.parser, url, def, mesh.geometry, warp_glsl, uniforms);
  }
  gltf.scene.updateMatrixWorld(true);
  const camera = await first_camera(gltf.parser);
  // One lightmap texture per page (compose gives each page its own materials).
  const lightmaps = new Map();
  for (const m of gltf.parser.json.materials ?? [])
    if (m.extensions?.MOZ_lightmap) lightmaps.set(m.extensions.MOZ_lightmap.index, m.extensions.MOZ_lightmap.intensity);
  return { file, scene: gltf.scene, uniforms, meshes, camera, intensities: [...lightmaps.values()],
    warped: !!gltf.parser.json.extensionsRequired?.includes(kWarp) };
}

// The scene's first perspective camera, nodes visited depth first from the
// scene's roots as preview visits them: {node (its three.js object),
// perspective (its glTF parameters)}, or null.
async function first_camera(parser) {
  const json = parser.json;
  const find = (index) => {
    const node = json.nodes[index];
    if (json.cameras?.[node.camera]?.type === "perspective") return index;
    for (const child of node.children ?? []) {
      const found = find(child);
      if (found !== null) return found;
    }
    return null;
  };
  for (const root of json.scenes?.[json.scene ?? 0]?.nodes ?? []) {
    const index = find(root);
    if (index !== null) return { node: await parser.getDependency("node", index), perspective: json.cameras[json.nodes[index].camera].perspective };
  }
  return null;
}

// The bounding box of a side's receivers (emitters left out, as preview frames them).
function receiver_box(side) {
  const box = new THREE.Box3();
  for (const mesh of side.meshes) if (!("EMITTER" in mesh.material.defines)) box.expandByObject(mesh, true);
  return box;
}

// preview's framing_camera: the receivers' bounding box seen from the front
// right, 35° above the horizon, all of it in a 45° field of view.
function framing_camera(side) {
  const box = receiver_box(side);
  const fov = 45;
  const centre = box.getCenter(new THREE.Vector3());
  const radius = 0.5 * box.getSize(new THREE.Vector3()).length();
  const distance = radius / Math.sin(0.5 * fov * Math.PI / 180);
  const eye = centre.clone().addScaledVector(new THREE.Vector3(0.55, 0.7, 0.9).normalize(), distance);
  return { eye, target: centre, up: new THREE.Vector3(0, 1, 0), fov, distance };
}

// preview's scene_camera: the glTF camera's position, its node's −Z forward
// and +Y up, its yfov, and its aspectRatio for the picture's height. The
// orbit target lies ahead at the distance of the receivers' centre.
function scene_camera(side) {
  const world = side.camera.node.matrixWorld;
  const eye = new THREE.Vector3().setFromMatrixPosition(world);
  const forward = new THREE.Vector3(0, 0, -1).transformDirection(world);
  const up = new THREE.Vector3(0, 1, 0).transformDirection(world);
  const box = receiver_box(side);
  const distance = Math.max(eye.distanceTo(box.getCenter(new THREE.Vector3())), 1e-3 * box.getSize(new THREE.Vector3()).length());
  const { yfov, aspectRatio } = side.camera.perspective;
  return { eye, target: eye.clone().addScaledVector(forward, distance), up, fov: THREE.MathUtils.radToDeg(yfov), aspect: aspectRatio, distance };
}

function parsed_camera(text, fallback) {
  const v = text.split(",").map(Number);
  if ((v.length !== 6 && v.length !== 7) || v.some((x) => !Number.isFinite(x))) throw new Error(`camera: "${text}" is not ex,ey,ez,tx,ty,tz[,fov]`);
  const eye = new THREE.Vector3(v[0], v[1], v[2]), target = new THREE.Vector3(v[3], v[4], v[5]);
  return { eye, target, up: new THREE.Vector3(0, 1, 0), fov: v[6] ?? fallback.fov, distance: eye.distanceTo(target) };
}

const kDisplay = {
  vertexShader: `
    in vec3 position;
    void main() { gl_Position = vec4(position.xy, 0.0, 1.0); }`,
  fragmentShader: `
    precision highp float;
    uniform highp sampler2D radiance;
    uniform vec2 origin;
    uniform float scale;
    out vec4 colour;
    float srgb(float v) {
      v = clamp(v, 0.0, 1.0);
      return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
    }
    void main() {
      ivec2 p = 2 * ivec2(gl_FragCoord.xy - origin);
      vec3 sum = texelFetch(radiance, p, 0).rgb + texelFetch(radiance, p + ivec2(1, 0), 0).rgb +
                 texelFetch(radiance, p + ivec2(0, 1), 0).rgb + texelFetch(radiance, p + ivec2(1, 1), 0).rgb;
      vec3 L = 0.25 * sum * scale;
      colour = vec4(srgb(L.r), srgb(L.g), srgb(L.b), 1.0);
    }`,
};

// preview's auto_exposure_scale on the 2×2-averaged radiance of one side.
function auto_exposure(renderer, target, width, height) {
  const pixels = new Float32Array(4 * target.width * target.height);
  renderer.readRenderTargetPixels(target, 0, 0, target.width, target.height, pixels);
  const luminance = [];
  for (let y = 0; y < height; ++y)
    for (let x = 0; x < width; ++x) {
      let l = 0;
      for (const [dx, dy] of [[0, 0], [1, 0], [0, 1], [1, 1]]) {
        const i = 4 * ((2 * y + dy) * target.width + 2 * x + dx);
        l += 0.2126 * pixels[i] + 0.7152 * pixels[i + 1] + 0.0722 * pixels[i + 2];
      }
      if (l > 0) luminance.push(l / 4);
    }
  if (luminance.length === 0) return 1;
  const sorted = Float32Array.from(luminance).sort();
  return 0.9 / sorted[Math.min(sorted.length - 1, Math.floor(0.99 * sorted.length))];
}

// "intensity 12.9 lx", or for a scene on several lightmap pages "4 pages, intensity 3.1 to 12.9 lx".
function intensity_label(intensities) {
  if (intensities.length === 0) return "no MOZ_lightmap";
  const [lo, hi] = [Math.min(...intensities), Math.max(...intensities)].map((i) => i.toPrecision(4));
  return intensities.length === 1 ? `intensity ${hi} lx` : `${intensities.length} pages, intensity ${lo} to ${hi} lx`;
}

async function main() {
  const warp_glsl = await text("/app/warp_lookup.glsl");
  const files = [params.get("left") ?? "standard.gltf", params.get("right") ?? "final.gltf"];
  const sides = await Promise.all(files.map((file) => load_side(file, warp_glsl)));
  // preview's default_camera: --camera, else the left scene's first glTF camera, else the framing view.
  const view = params.get("camera") ? parsed_camera(params.get("camera"), { fov: 45 })
    : sides[0].camera ? scene_camera(sides[0]) : framing_camera(sides[0]);
  const width = Number(params.get("size")) || Math.max(64, Math.floor((innerWidth - kGap) / 2));
  const height = view.aspect > 0 ? Math.min(8192, Math.max(16, Math.round(width / view.aspect))) : Math.floor((width * 3) / 4);
  const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(2 * width + kGap, height);
  renderer.setClearColor(0x000000, 1);
  renderer.autoClear = false;
  document.body.prepend(renderer.domElement);

  const camera = new THREE.PerspectiveCamera(view.fov, width / height, view.distance / 100, view.distance * 100);
  camera.position.copy(view.eye);
  camera.up.copy(view.up);  // before the controls: they orbit about it
  camera.lookAt(view.target);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.copy(view.target);
  controls.update();

  const targets = sides.map(() => new THREE.WebGLRenderTarget(2 * width, 2 * height, {
    type: THREE.FloatType, minFilter: THREE.NearestFilter, magFilter: THREE.NearestFilter, depthBuffer: true,
  }));
  const display = new THREE.RawShaderMaterial({
    glslVersion: THREE.GLSL3, ...kDisplay, depthTest: false,
    uniforms: { radiance: { value: null }, origin: { value: new THREE.Vector2() }, scale: { value: 1 } },
  });
  const quad = new THREE.Mesh(new THREE.PlaneGeometry(2, 2), display);
  const screen = new THREE.Camera();
  const ev = Number(params.get("exposure") ?? 0);
  let scale = null;

  const draw = () => {
    for (let s = 0; s < 2; ++s) {
      renderer.setRenderTarget(targets[s]);
      renderer.clear();
      renderer.render(sides[s].scene, camera);
    }
    if (scale === null) scale = auto_exposure(renderer, targets[0], width, height) * 2 ** ev;
    renderer.setRenderTarget(null);
    renderer.clear();
    for (let s = 0; s < 2; ++s) {
      const x = s * (width + kGap);
      renderer.setViewport(x, 0, width, height);
      display.uniforms.radiance.value = targets[s].texture;
      display.uniforms.origin.value.set(x, 0);
      display.uniforms.scale.value = scale;
      renderer.render(quad, screen);
    }
    renderer.setViewport(0, 0, 2 * width + kGap, height);
  };
  const set_grid = (on) => {
    for (const side of sides) for (const u of side.uniforms) u.texelGrid.value = on;
    draw();
  };
  let grid = params.get("grid") === "1";
  set_grid(grid);
  controls.addEventListener("change", draw);
  document.getElementById("grid").onclick = () => set_grid((grid = !grid));
  document.getElementById("exposure").onclick = () => ((scale = null), draw());
  addEventListener("keydown", (e) => {
    if (e.key === "g") set_grid((grid = !grid));
    if (e.key === "e") (scale = null), draw();
  });
  document.getElementById("labels").textContent = sides
    .map((s, i) => `${i ? "right" : "left"}: ${s.file}${s.warped ? " (warp layout)" : ""}, ` +
      intensity_label(s.intensities))
    .join(" | ");
  status.textContent = "";
  document.body.dataset.ready = "true";
}

main().catch((error) => {
  status.textContent = `error: ${error.message}`;
  document.body.dataset.error = error.message;
  console.error(error);
});
