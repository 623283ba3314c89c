// A real S3-compatible server for the tests: moto's standalone server (PyPI `moto[server]`,
// which scripts/setup.sh installs into build/venv), on 127.0.0.1 and an ephemeral port.
// Missing, it fails the test that wanted it, loudly: the S3 store is not to go untested.
import { spawn } from 'node:child_process';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { CreateBucketCommand, ListObjectsV2Command, S3Client } from '@aws-sdk/client-s3';
import { root } from './cli_helpers.js';

export const MOTO_PYTHON = path.join(root, 'build', 'venv', 'bin', 'python');

// moto's server, stopping by itself once its stdin closes: so it dies with the test
// process, however that ends.
const LAUNCH = `
import os, sys, threading
threading.Thread(target=lambda: (sys.stdin.read(), os._exit(0)), daemon=True).start()
from moto.server import main
main(['-H', '127.0.0.1', '-p', '0'])
`;

/** Starts moto; resolves { endpoint, env, s3, createBucket(name), keys(bucket), close() }. */
export async function startMoto() {
  if (!existsSync(MOTO_PYTHON)) {
    throw new Error(`moto is not installed (${MOTO_PYTHON} is missing): run scripts/setup.sh, which installs moto[server] into build/venv`);
  }
  const child = spawn(MOTO_PYTHON, ['-c', LAUNCH], { stdio: ['pipe', 'pipe', 'pipe'] });
  const endpoint = await new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(() => reject(new Error(`moto did not start: ${out}`)), 30000);
    const onData = (d) => {
      out += d;
      const m = /Running on (http:\/\/127\.0\.0\.1:\d+)/.exec(out);
      if (m) {
        clearTimeout(timer);
        resolve(m[1]);
      }
    };
    child.stdout.on('data', onData);
    child.stderr.on('data', onData);
    child.once('exit', (code) => reject(new Error(`moto exited (${code}): ${out}`)));
  });
  child.stdout.resume();
  child.stderr.resume();
  const env = { AWS_ENDPOINT_URL_S3: endpoint, AWS_REGION: 'us-east-1', AWS_ACCESS_KEY_ID: 'test', AWS_SECRET_ACCESS_KEY: 'test' };
  const s3 = new S3Client({ region: 'us-east-1', endpoint, forcePathStyle: true, credentials: { accessKeyId: 'test', secretAccessKey: 'test' } });
  return {
    endpoint,
    env,
    s3,
    createBucket: (name) => s3.send(new CreateBucketCommand({ Bucket: name })),
    /** Every key in `bucket`, sorted. */
    async keys(bucket) {
      const keys = [];
      for (let token; ;) {
        const page = await s3.send(new ListObjectsV2Command({ Bucket: bucket, ContinuationToken: token }));
        keys.push(...(page.Contents ?? []).map((o) => o.Key));
        if (!page.IsTruncated) return keys.sort();
        token = page.NextContinuationToken;
      }
    },
    close() {
      s3.destroy();
      child.stdin.end();
      child.kill();
    },
  };
}
