// Runs a wasm32-wasip1 command module under node's WASI (preview1), with the given arguments,
// and exits with its exit code: `node .ci/wasi-run.mjs program.wasm [args...]`. Used by
// .ci/cross.sh. The module gets no preopened directories and no environment: the programs it
// runs only print to stdout.
import { readFile } from "node:fs/promises";
import { argv, exit } from "node:process";
import { WASI } from "node:wasi";

const [program, ...args] = argv.slice(2);
if (!program) {
  console.error("usage: node .ci/wasi-run.mjs program.wasm [args...]");
  exit(2);
}
const wasi = new WASI({ version: "preview1", args: [program, ...args], env: {}, returnOnExit: true });
const module = await WebAssembly.compile(await readFile(program));
const instance = await WebAssembly.instantiate(module, wasi.getImportObject());
exit(wasi.start(instance));
