// The viewer in Debian's headless Chromium (WebGL on SwiftShader, the CPU
// renderer) against preview's render of the same camera: the demo's
// standard and adaptive layouts, a warp layout against the mesh layout it
// stands for, a small scene of the material and camera features both read,
// and a scene on four lightmap pages against the same scene on one.
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { mkdirSync, readFileSync, writeFileSync } from "node:fs";
import path from "node:path";
import { after, before, test } from "node:test";

import { chromium } from "../../web/test_deps.mjs";
import { pipeline, scratch, source_dir, tool, tools_dir } from "./harness.mjs";
import { write_material_scene } from "./material_scene.mjs";
import { lit_difference, picture, start_viewer } from "./viewer_harness.mjs";

const kChromium = process.env.LM_CHROMIUM ?? "/usr/bin/chromium";
const kSize = 320;  // pixels per side; preview's --size, its height 3/4 of it
const kGap = 8;
// Mean absolute difference of the lit pixels, in 8-bit levels. The two
// renderers share camera, exposure rule, 2x2 samples and bilinear lookup;
// what differs is the lightmap's 8-bit sRGB storage (half a level at most,
// before exposure), rasterisation against ray casting at silhouettes and
// triangle edges (a pixel there can differ by its whole value), and float
// precision. Measured 0.25 levels on the standard side, 0.26 on the warp
// layout's (docs/compose.md "Tests").
const kTolerance = 0.5;
// The grid lines are 0.12 texel wide, a texel about a pixel here: a pixel on
// one covers it in one renderer's 2x2 samples and misses it in the other's
// more often (measured 2.07 and 2.15); a grid half a texel off measures 13.5.
const kGridTolerance = 3;
// One lightmap page against four at the same texel density: the same
// irradiance on other texel grids, each page in its own 8-bit steps (its own
// intensity). Measured 0.036 levels; page 0's lightmap on every material 21.
const kPagesTolerance = kTolerance;

let browser, out, viewer;
// final.gltf is the warp layout: its lightmap is read through the warp map
// its ADLM_lightmap_warp extension names (warp.png, the 16-bit copy of
// relax's warp.exr), so preview reads final.exr through warp.exr.
const final_warp = () => ["--compare-warp", path.join(out, "warp.exr")];

before(async () => {
  out = scratch("browser");
  pipeline(path.join(source_dir, "scenes", "demo.gltf"), out, ["final.gltf", "standard.gltf"],
    { RESOLUTION: 256, SAMPLES: 16, LAYOUT: "warp" });
  viewer = await start_viewer(out);
  browser = await chromium.launch({
    executablePath: kChromium,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
      "--disable-component-update", "--disable-sync", "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
  });
});

after(async () => {
  await browser?.close();
  viewer?.server.kill("SIGINT");
});

// The viewer's canvas at `query`, as a picture.
async function screenshot(query) {
  const page = await browser.newPage({ viewport: { width: 2 * kSize + kGap + 40, height: kSize } });
  try {
    // An error the page throws outside the viewer's own handling (a syntax error in a module, say) ends the
    // wait at once instead of after its timeout.
    const thrown = new Promise((_, reject) => page.on("pageerror", (e) => reject(new Error(`the page threw: ${e.message}`))));
    thrown.catch(() => {});
    await page.goto(`${viewer.url}?size=${kSize}&${query}`);
    await Promise.race([
      page.waitForFunction(() => document.body.dataset.ready || document.body.dataset.error, null, { timeout: 60000 }),
      thrown,
    ]);
    const error = await page.evaluate(() => document.body.dataset.error);
    assert.equal(error, undefined, `the page failed: ${error}`);
    return picture(await page.locator("canvas").screenshot());
  } finally {
    await page.close();
  }
}

function assert_close(name, difference, tolerance = kTolerance) {
  console.log(`${name}: ${difference.lit} lit pixels, mean |difference| ${difference.mean.toFixed(3)} levels`);
  assert.ok(difference.lit > 0.1 * difference.pixels, `${name}: almost nothing lit`);
  assert.ok(difference.mean <= tolerance, `${name}: mean |difference| ${difference.mean.toFixed(3)} > ${tolerance} levels`);
}

test("the demo's standard and adaptive layouts look in Chromium as preview draws them", async () => {
  const reference = path.join(out, "preview.png");
  tool("preview", path.join(out, "standard.gltf"), path.join(out, "standard.exr"), "--compare", path.join(out, "final.gltf"),
    "--compare-lightmap", path.join(out, "final.exr"), ...final_warp(), "--size", String(kSize), "-o", reference);
  const shot = await screenshot("left=standard.gltf&right=final.gltf");
  const expected = await picture(reference);
  assert_close("standard", lit_difference(shot, 0, expected, 0, kSize));
  assert_close("adaptive", lit_difference(shot, kSize + kGap, expected, kSize + kGap, kSize));
});

test("the texel grid lies where preview draws it", async () => {
  const reference = path.join(out, "grid.png");
  tool("preview", path.join(out, "standard.gltf"), path.join(out, "standard.exr"), "--compare", path.join(out, "final.gltf"),
    "--compare-lightmap", path.join(out, "final.exr"), ...final_warp(), "--size", String(kSize), "--texel-grid", "-o", reference);
  const shot = await screenshot("left=standard.gltf&right=final.gltf&grid=1");
  const expected = await picture(reference);
  assert_close("standard, texel grid", lit_difference(shot, 0, expected, 0, kSize), kGridTolerance);
  assert_close("adaptive, texel grid", lit_difference(shot, kSize + kGap, expected, kSize + kGap, kSize), kGridTolerance);
});

test("a warp layout's lookup draws what the mesh layout it stands for draws", async () => {
  // An affine warp: the bilinear blend of its nodes is the same affine map,
  // so moving each vertex's TEXCOORD_1 through it gives the same lightmap UV
  // at every pixel, which preview can draw.
  execFileSync(path.join(tools_dir, "make_affine_warp_case"), [path.join(out, "atlas.gltf"), path.join(out, "affine-warp.exr"),
    path.join(out, "affine.gltf")]);
  tool("compose", "--direct", path.join(out, "pass0.exr"), "--seams", path.join(out, "atlas.gltf"), "-o", path.join(out, "warped.exr"),
    "--scene-out", path.join(out, "warped.gltf"), "--warp", path.join(out, "affine-warp.exr"));
  const reference = path.join(out, "affine.png");
  tool("preview", path.join(out, "affine.gltf"), path.join(out, "warped.exr"), "--size", String(kSize), "-o", reference);
  const shot = await screenshot("left=warped.gltf&right=standard.gltf");
  assert_close("warp layout", lit_difference(shot, 0, await picture(reference), 0, kSize));
  // And the warp matters: drawn without it, the picture is another one.
  const unwarped = path.join(out, "unwarped.png");
  tool("preview", path.join(out, "atlas.gltf"), path.join(out, "warped.exr"), "--size", String(kSize), "-o", unwarped);
  const without = lit_difference(shot, 0, await picture(unwarped), 0, kSize);
  console.log(`without the warp: mean |difference| ${without.mean.toFixed(3)} levels`);
  assert.ok(without.mean > 10 * kTolerance, "the warp changed nothing");
});

test("vertex colours, a transformed texture, a texture on TEXCOORD_1 and the glTF camera look as preview draws them", async () => {
  // Its run goes into a folder of the served one: the viewer reads materials/*.gltf.
  const run = path.join(out, "materials");
  const scene = path.join(scratch("materials"), "materials.gltf");
  write_material_scene(scene);
  pipeline(scene, run, ["final.gltf", "standard.gltf"]);
  const reference = path.join(run, "preview.png");
  tool("preview", path.join(run, "standard.gltf"), path.join(run, "standard.exr"), "--compare", path.join(run, "final.gltf"),
    "--compare-lightmap", path.join(run, "final.exr"), "--compare-warp", path.join(run, "warp.exr"), "--size", String(kSize),
    "-o", reference);
  const shot = await screenshot("left=materials/standard.gltf&right=materials/final.gltf");
  const expected = await picture(reference);
  // The camera's aspect ratio 1.5 sets the height of both pictures.
  assert.equal(expected.height, Math.round(kSize / 1.5), "preview's picture is not as high as the camera's aspect ratio says");
  assert.equal(shot.height, expected.height, "the viewer's picture is not as high as the camera's aspect ratio says");
  assert_close("materials, standard", lit_difference(shot, 0, expected, 0, kSize));
  assert_close("materials, adaptive", lit_difference(shot, kSize + kGap, expected, kSize + kGap, kSize));
});

// scenes/real/room.glb at 16 texels a metre, unwrapped, baked and composed
// in `run` as `name`.gltf: on one 512² page, or on 256² pages (four).
function room_at_16_texels_per_metre(run, name, resolution) {
  const atlas = path.join(run, `${name}-atlas.glb`);
  tool("unwrap", path.join(source_dir, "scenes", "real", "room.glb"), "-o", atlas, "--resolution", String(resolution),
    "--texels-per-unit", "16");
  const pages = JSON.parse(glb_json(atlas)).asset.extras.lightmap.pages ?? 1;
  const layers = [];
  for (let page = 0; page < pages; ++page) {
    const direct = path.join(run, `${name}-direct-${page}.exr`);
    tool("bake", atlas, "--page", String(page), "--samples", "4", "-o", direct);
    layers.push("--direct", direct, "-o", path.join(run, `${name}-final-${page}.exr`));
  }
  tool("compose", ...layers, "--seams", atlas, "--scene-out", path.join(run, `${name}.gltf`));
  return pages;
}

// The JSON chunk of a .glb (glTF 2.0 §4.4).
function glb_json(glb) {
  const bytes = readFileSync(glb);
  return bytes.subarray(20, 20 + bytes.readUInt32LE(12)).toString("utf8");
}

test("a scene on four lightmap pages draws each page's lightmap on its own meshes", async () => {
  const run = path.join(out, "pages");
  mkdirSync(run, { recursive: true });
  assert.equal(room_at_16_texels_per_metre(run, "one", 512), 1);
  assert.equal(room_at_16_texels_per_metre(run, "paged", 256), 4);
  // The same irradiance on other texel grids, each side exposed alike (the left side's exposure).
  const shot = await screenshot("left=pages/one.gltf&right=pages/paged.gltf");
  assert_close("four pages against one", lit_difference(shot, 0, shot, kSize + kGap, kSize), kPagesTolerance);
  // And the pages matter: page 0's lightmap on every material is another picture.
  const paged = JSON.parse(readFileSync(path.join(run, "paged.gltf"), "utf8"));
  const page0 = paged.materials.find((m) => m.extensions?.MOZ_lightmap).extensions;
  for (const material of paged.materials)
    if (material.extensions?.MOZ_lightmap) Object.assign(material.extensions, structuredClone(page0));
  writeFileSync(path.join(run, "page0.gltf"), JSON.stringify(paged));
  const wrong = await screenshot("left=pages/one.gltf&right=pages/page0.gltf");
  const difference = lit_difference(wrong, 0, wrong, kSize + kGap, kSize);
  console.log(`page 0's lightmap everywhere: mean |difference| ${difference.mean.toFixed(3)} levels`);
  assert.ok(difference.mean > 4 * kPagesTolerance, "drawing every page with page 0's lightmap changed nothing");
});
