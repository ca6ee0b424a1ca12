// Every glTF and glb the suite writes passes the Khronos glTF-Validator with
// no error and no warning: unwrap's atlas, remap's adaptive layout, compose's
// --scene-out (.gltf and .glb, the mesh layout and the warp layout), on every
// shipped scene, both real scenes (one on four lightmap pages too) and an
// OBJ without texture coordinates; and
// the warp layout lists its extension as required (which a stock loader
// must refuse), the mesh layout none.
import assert from "node:assert/strict";
import { readdirSync, readFileSync, writeFileSync } from "node:fs";
import path from "node:path";
import { test } from "node:test";

import { GLTFLoader } from "../../web/test_deps.mjs";

import { problems, validate_file } from "../../web/validate.mjs";
import { pipeline, scratch, source_dir, tool } from "./harness.mjs";

async function assert_valid(file) {
  const report = await validate_file(file);
  assert.deepEqual(problems(report), [], `${file}: the validator found problems`);
  assert.equal(report.issues.numErrors + report.issues.numWarnings, 0);
}

// The mesh layout and the warp layout of a run's final lightmap, as .gltf and .glb.
function compose_both_layouts(out, layout, lightmap) {
  tool("compose", "--direct", path.join(out, lightmap), "--seams", path.join(out, layout), "-o", path.join(out, "final.exr"),
    "--scene-out", path.join(out, "final.gltf"), "--glb", path.join(out, "final.glb"));
  tool("compose", "--direct", path.join(out, "pass0.exr"), "--seams", path.join(out, "atlas.gltf"), "-o", path.join(out, "warped.exr"),
    "--scene-out", path.join(out, "warped.gltf"), "--glb", path.join(out, "warped.glb"), "--warp", path.join(out, "warp.exr"));
}

const shipped = readdirSync(path.join(source_dir, "scenes")).filter((f) => f.endsWith(".gltf")).sort();

for (const file of shipped) {
  test(`every file written for scenes/${file} is valid glTF`, async () => {
    const out = scratch(path.basename(file, ".gltf"));
    // small_occluders' 973 charts need more than 64² texels.
    const resolution = file === "small_occluders.gltf" ? 128 : 64;
    pipeline(path.join(source_dir, "scenes", file), out, ["pass1.exr", "warp.exr"], { RESOLUTION: resolution, LAYOUT: "mesh" });
    compose_both_layouts(out, "adaptive.gltf", "pass1.exr");
    for (const written of ["atlas.gltf", "adaptive.gltf", "final.gltf", "final.glb", "warped.gltf", "warped.glb"])
      await assert_valid(path.join(out, written));
  });
}

for (const file of ["room.glb", "living_room.glb"]) {
  test(`unwrap's atlas and compose's scene of scenes/real/${file} are valid glTF`, async () => {
    const out = scratch(path.basename(file, ".glb"));
    tool("unwrap", path.join(source_dir, "scenes", "real", file), "-o", path.join(out, "atlas.glb"), "--resolution", "256");
    tool("bake", path.join(out, "atlas.glb"), "-o", path.join(out, "pass0.exr"), "--samples", "1");
    tool("compose", "--direct", path.join(out, "pass0.exr"), "--seams", path.join(out, "atlas.glb"), "-o", path.join(out, "final.exr"),
      "--scene-out", path.join(out, "final.gltf"), "--glb", path.join(out, "final.glb"));
    for (const written of ["atlas.glb", "final.gltf", "final.glb"]) await assert_valid(path.join(out, written));
  });
}

test("compose's scene of scenes/real/room.glb on four lightmap pages is valid glTF, in both layouts", async () => {
  const out = scratch("pages");
  const atlas = path.join(out, "atlas.glb");
  tool("unwrap", path.join(source_dir, "scenes", "real", "room.glb"), "-o", atlas, "--resolution", "256", "--texels-per-unit", "16");
  const pages = [0, 1, 2, 3];
  const file = (stem, page) => path.join(out, `${stem}-${page}.exr`);
  for (const page of pages) {
    tool("bake", atlas, "--page", String(page), "--samples", "1", "-o", file("pass0", page));
    tool("wavelet", file("pass0", page), "-o", file("gradient", page));
    tool("relax", file("gradient", page), "-o", file("warp", page), "--atlas", atlas, "--page", String(page), "--cell", "4");
  }
  const layers = pages.flatMap((page) => ["--direct", file("pass0", page)]);
  tool("compose", ...layers, ...pages.flatMap((page) => ["-o", file("final", page)]), "--seams", atlas,
    "--scene-out", path.join(out, "final.gltf"), "--glb", path.join(out, "final.glb"));
  tool("compose", ...layers, ...pages.flatMap((page) => ["-o", file("warped", page), "--warp", file("warp", page)]), "--seams", atlas,
    "--scene-out", path.join(out, "warped.gltf"), "--glb", path.join(out, "warped.glb"));
  for (const written of ["final.gltf", "final.glb", "warped.gltf", "warped.glb"]) await assert_valid(path.join(out, written));
  const warped = JSON.parse(readFileSync(path.join(out, "warped.gltf"), "utf8"));
  assert.deepEqual(warped.asset.extras.lightmap.page_files.map((f) => f.warp.exr), pages.map((page) => `warp-${page}.exr`));
});

test("an OBJ without texture coordinates unwraps to a valid glb (TEXCOORD_0 written)", async () => {
  const out = scratch("obj");
  const corners = [0, 1].flatMap((x) => [0, 1].flatMap((y) => [0, 1].map((z) => `v ${x} ${y} ${z}`)));
  const faces = ["1 3 4 2", "5 6 8 7", "1 2 6 5", "3 7 8 4", "1 5 7 3", "2 4 8 6"].map((f) => `f ${f}`);
  writeFileSync(path.join(out, "box.obj"), [...corners, ...faces, ""].join("\n"));
  tool("unwrap", path.join(out, "box.obj"), "-o", path.join(out, "atlas.glb"), "--resolution", "32");
  await assert_valid(path.join(out, "atlas.glb"));
});

// The glTF spec has a loader fail on an extension in extensionsRequired that
// it does not support (§3.12); three.js's GLTFLoader warns and goes on, so
// what is checked here is that it sees the warp layout as one it cannot
// draw. Only the extension lists are given to it: node has no image decoder.
async function loader_warnings(file) {
  const { asset, extensionsUsed, extensionsRequired } = JSON.parse(readFileSync(file, "utf8"));
  const warnings = [];
  const warn = console.warn;
  console.warn = (...args) => warnings.push(args.join(" "));
  try {
    const lists = JSON.stringify({ asset, extensionsUsed, extensionsRequired });
    await new Promise((resolve, reject) => new GLTFLoader().parse(lists, path.dirname(file) + "/", resolve, reject));
  } finally {
    console.warn = warn;
  }
  return warnings.filter((w) => w.includes("Unknown extension"));
}

test("the warp layout requires its extension, the mesh layout requires none", async () => {
  const out = scratch("stock");
  pipeline(path.join(source_dir, "scenes", "cube.gltf"), out, ["pass1.exr", "warp.exr"], { LAYOUT: "mesh" });
  compose_both_layouts(out, "adaptive.gltf", "pass1.exr");
  const warped = JSON.parse(readFileSync(path.join(out, "warped.gltf"), "utf8"));
  assert.deepEqual(warped.extensionsRequired, ["ADLM_lightmap_warp"]);
  assert.deepEqual(await loader_warnings(path.join(out, "warped.gltf")), ['THREE.GLTFLoader: Unknown extension "ADLM_lightmap_warp".']);
  const final = JSON.parse(readFileSync(path.join(out, "final.gltf"), "utf8"));
  assert.equal(final.extensionsRequired, undefined, "the mesh layout draws in any loader");
  assert.deepEqual(await loader_warnings(path.join(out, "final.gltf")), []);
});
