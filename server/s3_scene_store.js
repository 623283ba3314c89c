// The scene store in an S3-compatible object store (AWS S3, MinIO, Ceph, R2, …): the way
// past one machine, since every server process then sees the same scenes. One object a
// scene, `<prefix><id>.dp` (and its thumbnail, `<prefix><id>.png`); objects are written
// once with If-None-Match: *, so S3 itself arbitrates between identical uploads racing on
// different servers.
//
// put() holds the upload in memory (at most the server's --max-upload-mb) because the key
// is the hash of the whole file and S3 wants the key before the first byte.
import { createHash } from 'node:crypto';
import { GetObjectCommand, HeadObjectCommand, PutObjectCommand, S3Client } from '@aws-sdk/client-s3';
import { isSceneId } from './scene_store.js';

const status = (e) => e?.$metadata?.httpStatusCode;

export class S3SceneStore {
  /**
   * `s3://bucket/prefix`, configured from the environment: AWS_ENDPOINT_URL_S3 or
   * AWS_ENDPOINT_URL (a custom endpoint also switches to path-style URLs, which the
   * self-hosted stores need), AWS_REGION, and AWS_ACCESS_KEY_ID / AWS_SECRET_ACCESS_KEY
   * / AWS_SESSION_TOKEN, else the SDK's default credential chain.
   */
  static fromUrl(url, env = process.env) {
    const m = /^s3:\/\/([a-z0-9][a-z0-9.-]{1,61}[a-z0-9])(?:\/(.*))?$/.exec(url);
    if (!m) throw new Error(`--store ${url}: expected s3://bucket/prefix`);
    const prefix = m[2] ? m[2].replace(/\/*$/, '/') : '';
    const endpoint = env.AWS_ENDPOINT_URL_S3 || env.AWS_ENDPOINT_URL || undefined;
    const credentials = env.AWS_ACCESS_KEY_ID
      ? { accessKeyId: env.AWS_ACCESS_KEY_ID, secretAccessKey: env.AWS_SECRET_ACCESS_KEY ?? '', sessionToken: env.AWS_SESSION_TOKEN }
      : undefined;
    const client = new S3Client({
      region: env.AWS_REGION || env.AWS_DEFAULT_REGION || 'us-east-1',
      endpoint,
      forcePathStyle: Boolean(endpoint),
      credentials,
      // The SDK's default CRC trailers are not understood by every S3-compatible store;
      // Content-MD5 (below) is, and checks the bytes in transit just as well.
      requestChecksumCalculation: 'WHEN_REQUIRED',
      responseChecksumValidation: 'WHEN_REQUIRED',
    });
    return new S3SceneStore(client, m[1], prefix, url);
  }

  constructor(client, bucket, prefix, description) {
    this.client = client;
    this.bucket = bucket;
    this.prefix = prefix;
    this.description = description;
  }

  keyOf(id) {
    if (!isSceneId(id)) throw new Error(`not a scene id: ${id}`);
    return `${this.prefix}${id}.dp`;
  }

  async put(chunks) {
    const parts = [];
    for await (const chunk of chunks) parts.push(chunk);
    const bytes = Buffer.concat(parts);
    const id = createHash('sha256').update(bytes).digest('hex');
    const put = new PutObjectCommand({
      Bucket: this.bucket,
      Key: this.keyOf(id),
      Body: bytes,
      ContentLength: bytes.length,
      ContentMD5: createHash('md5').update(bytes).digest('base64'),
      ContentType: 'application/octet-stream',
      IfNoneMatch: '*',
    });
    for (let attempt = 1; ; attempt++) {
      try {
        await this.client.send(put);
        return { id, created: true };
      } catch (e) {
        if (status(e) === 412) return { id, created: false }; // the object exists
        // 409: an identical upload is in flight elsewhere; S3 asks for a retry, which
        // then meets either its object (412) or its failure (and writes).
        if (status(e) !== 409 || attempt === 5) throw e;
        await new Promise((resolve) => setTimeout(resolve, 100 * attempt));
      }
    }
  }

  async stat(id) {
    try {
      const head = await this.client.send(new HeadObjectCommand({ Bucket: this.bucket, Key: this.keyOf(id) }));
      return { size: head.ContentLength };
    } catch (e) {
      if (status(e) === 404) return null;
      throw e;
    }
  }

  async open(id, { start, end }) {
    const got = await this.client.send(new GetObjectCommand({ Bucket: this.bucket, Key: this.keyOf(id), Range: `bytes=${start}-${end}` }));
    return got.Body;
  }

  // A scene's thumbnail, `<prefix><id>.png` (server/scene_thumbnail.js), written once.
  async putThumbnail(id, bytes) {
    try {
      await this.client.send(new PutObjectCommand({
        Bucket: this.bucket,
        Key: this.keyOf(id).replace(/\.dp$/, '.png'),
        Body: bytes,
        ContentLength: bytes.length,
        ContentMD5: createHash('md5').update(bytes).digest('base64'),
        ContentType: 'image/png',
        IfNoneMatch: '*',
      }));
      return { created: true };
    } catch (e) {
      if (status(e) === 412 || status(e) === 409) return { created: false }; // there, or being written
      throw e;
    }
  }

  async getThumbnail(id) {
    try {
      const got = await this.client.send(new GetObjectCommand({ Bucket: this.bucket, Key: this.keyOf(id).replace(/\.dp$/, '.png') }));
      return Buffer.from(await got.Body.transformToByteArray());
    } catch (e) {
      if (status(e) === 404) return null;
      throw e;
    }
  }
}
