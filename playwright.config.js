// Screenshot tests of the renderer (tests/screenshots, docs/RENDERING.md "Screenshot tests"):
// `npx playwright test` compares, `npx playwright test --update-snapshots` rewrites the
// baselines in tests/screenshots/__snapshots__. Debian's Chromium with the same SwiftShader
// flags as `diffpoints render` (cli/render.js); Playwright's own browser download is not used.
import { defineConfig } from '@playwright/test';
import { CHROMIUM_ARGS, chromiumPath } from './cli/render.js';

export default defineConfig({
  testDir: 'tests/screenshots',
  testMatch: '*.spec.js',
  snapshotPathTemplate: '{testDir}/__snapshots__/{arg}{ext}',
  outputDir: 'test-results',
  workers: 1, // SwiftShader uses the cores; one browser at a time
  fullyParallel: false,
  forbidOnly: true,
  retries: 0,
  timeout: 60_000,
  reporter: [['list']], // ends with "N passed (…)" / "N failed"
  // a missing baseline fails without being written; --update-snapshots overrides this
  updateSnapshots: 'none',
  expect: {
    timeout: 15_000,
    toHaveScreenshot: {
      // Measured byte-identical between runs on SwiftShader: no tolerance at all.
      maxDiffPixels: 0,
      threshold: 0,
      animations: 'disabled',
      caret: 'hide',
      scale: 'css',
    },
  },
  use: {
    browserName: 'chromium',
    headless: true,
    deviceScaleFactor: 1,
    launchOptions: { executablePath: chromiumPath(), args: CHROMIUM_ARGS },
    trace: 'off',
    screenshot: 'off',
    video: 'off',
  },
});
