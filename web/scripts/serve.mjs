#!/usr/bin/env node
/**
 * Builds Chahan (WebAssembly model + page) and serves it.
 *
 *   npm run serve                 → http://127.0.0.1:PORT/ (this machine only)
 *   npm run serve -- --lan        → https://<LAN address>:PORT/ on all interfaces, with a
 *                                   self-signed certificate (phones need HTTPS for motion
 *                                   sensors and WebXR; accept the certificate warning once)
 *   npm run serve -- --port 8080  → a fixed port (default: 4173, or the next free one)
 *   npm run serve -- --no-build   → serve the existing dist/
 */
import { spawnSync } from 'node:child_process';
import { networkInterfaces } from 'node:os';
import { join } from 'node:path';
import { build, preview } from 'vite';
import basicSsl from '@vitejs/plugin-basic-ssl';
import { webDir } from './lib/harness.mjs';

const args = process.argv.slice(2);
const lan = args.includes('--lan');
const portArg = args.indexOf('--port');
const port = portArg >= 0 ? Number(args[portArg + 1]) : 4173;
if (!Number.isInteger(port) || port < 0 || port > 65535) {
  console.error(`bad --port ${args[portArg + 1]}`);
  process.exit(2);
}

if (!args.includes('--no-build')) {
  const wasm = spawnSync(process.execPath, [join(webDir, 'scripts', 'build-wasm.mjs')], { stdio: 'inherit' });
  if (wasm.status !== 0) process.exit(wasm.status ?? 1);
  await build({ root: webDir, configFile: join(webDir, 'vite.config.ts'), logLevel: 'warn' });
}

const server = await preview({
  root: webDir,
  configFile: join(webDir, 'vite.config.ts'),
  plugins: lan ? [basicSsl({ name: 'chahan', certDir: join(webDir, '.cert') })] : [],
  preview: { host: lan ? '0.0.0.0' : '127.0.0.1', port, strictPort: false, open: false },
  logLevel: 'warn',
});
const actual = server.httpServer.address().port;
console.log('');
if (lan) {
  const addrs = Object.values(networkInterfaces())
    .flat()
    .filter((a) => a && a.family === 'IPv4' && !a.internal)
    .map((a) => a.address);
  console.log(`Chahan is running at https://127.0.0.1:${actual}/`);
  for (const a of addrs) console.log(`  on your network:  https://${a}:${actual}/`);
  console.log('  (self-signed certificate: accept the browser warning once on each device)');
} else {
  console.log(`Chahan is running at http://127.0.0.1:${actual}/`);
}
console.log('Press Ctrl+C to stop.');
