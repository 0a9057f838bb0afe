import { defineConfig } from 'vitest/config';

// base './' so that dist/ works from any path (a static host subfolder, file servers for phones).
export default defineConfig({
  base: './',
  publicDir: 'public',
  build: {
    target: 'es2022',
    // three.js alone is ~600 kB minified; that is expected, not a problem worth a warning.
    chunkSizeWarningLimit: 1500,
  },
  server: { host: '127.0.0.1' },
  preview: { host: '127.0.0.1' },
  test: {
    include: ['test/**/*.test.ts'],
    environment: 'node',
  },
});
