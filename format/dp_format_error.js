// What every .dp reader of this folder throws: the problem and the absolute byte offset.

export class DPFormatError extends Error {
  constructor(message, offset) {
    super(offset === undefined ? message : `${message} (at byte ${offset})`);
    this.name = 'DPFormatError';
    this.offset = offset;
  }
}
