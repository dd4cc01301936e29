"""A minimal MCAP reader that reads only what it is asked for.

It parses the summary section (channels, chunk indexes, metadata and
attachment indexes; schemas and statistics are skipped) from the end of the file, and
reads messages of chosen channels through each chunk's message indexes:
for an uncompressed chunk (rubsim's measured files) only the bytes of those
messages are read; a compressed chunk (truth sidecars) is read and
decompressed whole, its CRC checked, and kept for the next read (the last
four per file). ``bytes_read`` counts every byte
taken from the file. Record layouts: the MCAP specification, version 0.
"""

from __future__ import annotations

import os
import struct
import zlib
from dataclasses import dataclass, field

import zstandard

MAGIC = b"\x89MCAP0\r\n"
OP_FOOTER, OP_CHANNEL, OP_MESSAGE, OP_CHUNK = 0x02, 0x04, 0x05, 0x06
OP_MESSAGE_INDEX, OP_CHUNK_INDEX, OP_ATTACHMENT = 0x07, 0x08, 0x09
OP_ATTACHMENT_INDEX, OP_METADATA, OP_METADATA_INDEX = 0x0A, 0x0C, 0x0D
_FOOTER_LEN = 1 + 8 + 8 + 8 + 4
# opcode, record length, channel id, sequence, log time, publish time
_MESSAGE_HEAD = 1 + 8 + 2 + 4 + 8 + 8
# Decompressed chunks kept per file, so reading several truth topics one
# after another decompresses each chunk once (rubsim chunks: 1 MiB).
_CACHED_CHUNKS = 4
_U64, _U32, _U16 = struct.Struct("<Q"), struct.Struct("<I"), struct.Struct("<H")


class McapError(ValueError):
    """The file is not MCAP as this reader understands it."""


class _Cursor:
    """Reads little-endian fields off a bytes-like object."""

    __slots__ = ("buf", "pos")

    def __init__(self, buf, pos=0):
        self.buf, self.pos = buf, pos

    def u16(self):
        (v,) = _U16.unpack_from(self.buf, self.pos)
        self.pos += 2
        return v

    def u32(self):
        (v,) = _U32.unpack_from(self.buf, self.pos)
        self.pos += 4
        return v

    def u64(self):
        (v,) = _U64.unpack_from(self.buf, self.pos)
        self.pos += 8
        return v

    def raw(self, n):
        v = self.buf[self.pos : self.pos + n]
        if len(v) != n:
            raise McapError("record ends early")
        self.pos += n
        return v

    def string(self):
        return bytes(self.raw(self.u32())).decode()

    def string_map(self):
        end = self.u32() + self.pos
        out = {}
        while self.pos < end:
            k = self.string()
            out[k] = self.string()
        return out


@dataclass
class Channel:
    id: int
    schema_id: int
    topic: str
    message_encoding: str
    metadata: dict


@dataclass
class ChunkIndex:
    start_offset: int
    length: int
    message_index_offsets: dict  # channel id -> file offset of its MessageIndex
    compression: str
    compressed_size: int
    uncompressed_size: int


@dataclass
class Summary:
    channels: dict = field(default_factory=dict)  # id -> Channel
    chunks: list = field(default_factory=list)  # ChunkIndex, in file order
    metadata_indexes: list = field(default_factory=list)  # (offset, length, name)
    attachment_indexes: list = field(default_factory=list)  # (offset, length, name)


class McapFile:
    """One MCAP file opened for indexed reads (use as a context manager)."""

    def __init__(self, path):
        self.path = os.fspath(path)
        self._fd = os.open(self.path, os.O_RDONLY)
        self.size = os.fstat(self._fd).st_size
        self.bytes_read = 0
        self._decompressed = {}  # chunk offset -> records, the last _CACHED_CHUNKS
        try:
            self.summary = self._read_summary()
        except Exception:
            self.close()
            raise

    def close(self):
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def read(self, offset, length) -> bytes:
        data = os.pread(self._fd, length, offset)
        if len(data) != length:
            raise McapError(f"{self.path}: {length} bytes at {offset}: file ends early")
        self.bytes_read += length
        return data

    def _read_summary(self) -> Summary:
        if self.size < 2 * len(MAGIC) + _FOOTER_LEN:
            raise McapError(f"{self.path}: too short for MCAP ({self.size} bytes)")
        tail = self.read(self.size - len(MAGIC) - _FOOTER_LEN, _FOOTER_LEN + len(MAGIC))
        if tail[-len(MAGIC) :] != MAGIC or tail[0] != OP_FOOTER:
            raise McapError(f"{self.path}: no MCAP footer (truncated or not MCAP)")
        c = _Cursor(tail, 9)
        summary_start = c.u64()
        if summary_start == 0:
            raise McapError(f"{self.path}: no summary section")
        end = self.size - len(MAGIC) - _FOOTER_LEN
        section = self.read(summary_start, end - summary_start)
        s = Summary()
        pos = 0
        while pos < len(section):
            op = section[pos]
            (length,) = _U64.unpack_from(section, pos + 1)
            c = _Cursor(section[pos + 9 : pos + 9 + length])
            pos += 9 + length
            if op == OP_CHANNEL:
                cid, sid = c.u16(), c.u16()
                s.channels[cid] = Channel(cid, sid, c.string(), c.string(), c.string_map())
            elif op == OP_CHUNK_INDEX:
                c.u64(), c.u64()
                start, length_ = c.u64(), c.u64()
                offsets, map_end = {}, c.u32() + c.pos
                while c.pos < map_end:
                    cid = c.u16()
                    offsets[cid] = c.u64()
                c.u64()  # message index length
                s.chunks.append(ChunkIndex(start, length_, offsets, c.string(), c.u64(), c.u64()))
            elif op == OP_METADATA_INDEX:
                s.metadata_indexes.append((c.u64(), c.u64(), c.string()))
            elif op == OP_ATTACHMENT_INDEX:
                offset, length_ = c.u64(), c.u64()
                c.u64(), c.u64(), c.u64()
                s.attachment_indexes.append((offset, length_, c.string()))
        s.chunks.sort(key=lambda ch: ch.start_offset)
        return s

    def metadata(self) -> dict:
        """Every metadata record: name -> dict."""
        out = {}
        for offset, length, name in self.summary.metadata_indexes:
            record = self.read(offset, length)
            if record[0] != OP_METADATA:
                raise McapError(f"{self.path}: metadata index points at opcode {record[0]}")
            c = _Cursor(record, 9)
            c.string()
            out[name] = c.string_map()
        return out

    def attachment(self, name: str):
        """The data of the attachment called ``name``, or None; CRC checked."""
        for offset, length, n in self.summary.attachment_indexes:
            if n != name:
                continue
            record = self.read(offset, length)
            if record[0] != OP_ATTACHMENT:
                raise McapError(f"{self.path}: attachment index points at opcode {record[0]}")
            c = _Cursor(record, 9)
            c.u64(), c.u64(), c.string(), c.string()
            data = bytes(c.raw(c.u64()))
            crc = c.u32()  # over the record body before it
            if crc and zlib.crc32(record[9 : c.pos - 4]) != crc:
                raise McapError(f"{self.path}: attachment {name}: CRC mismatch")
            return data
        return None

    def messages(self, channel_ids):
        """Yields ``(channel id, log time ns, data)`` of the messages of
        ``channel_ids``, in file order (log-time order for rubsim files)."""
        wanted = set(channel_ids)
        sizes = {}  # channel id -> largest message data seen: the read-ahead
        for chunk in self.summary.chunks:
            indexes = [(cid, o) for cid, o in chunk.message_index_offsets.items() if cid in wanted]
            if not indexes:
                continue
            entries = sorted(e for cid, o in indexes for e in self._message_index(o, cid))
            if chunk.compression == "":
                yield from self._uncompressed(chunk, entries, sizes)
            else:
                yield from self._compressed(chunk, entries)

    def _message_index(self, offset, channel_id):
        """``(offset in chunk records, channel id)`` of each entry of one
        MessageIndex record."""
        head = self.read(offset, 9 + 2 + 4)
        if head[0] != OP_MESSAGE_INDEX or _U16.unpack_from(head, 9)[0] != channel_id:
            raise McapError(f"{self.path}: no message index of channel {channel_id} at {offset}")
        (n,) = _U32.unpack_from(head, 11)
        pairs = struct.unpack(f"<{n // 8}Q", self.read(offset + len(head), n))
        return [(o, channel_id) for o in pairs[1::2]]

    def _records_start(self, chunk: ChunkIndex) -> int:
        """File offset of the first record inside an uncompressed chunk."""
        # opcode, length, start, end, uncompressed size, crc, compression, records length
        return chunk.start_offset + 1 + 8 + 8 + 8 + 8 + 4 + 4 + len(chunk.compression) + 8

    def _uncompressed(self, chunk, entries, sizes):
        """Reads each message with its channel's largest size so far, spans
        that touch merged into one read; a message longer than its guess
        is read again whole (the first of each channel, normally)."""
        base = self._records_start(chunk)
        spans = []  # [start, end, entries]
        for off, cid in entries:
            end = off + _MESSAGE_HEAD + sizes.get(cid, 0)
            if spans and off <= spans[-1][1]:
                spans[-1][1] = max(spans[-1][1], end)
                spans[-1][2].append((off, cid))
            else:
                spans.append([off, end, [(off, cid)]])
        for start, end, members in spans:
            buf = self.read(base + start, end - start)
            for off, cid in members:
                rel = off - start
                (length,) = _U64.unpack_from(buf, rel + 1) if rel + 9 <= len(buf) else (None,)
                if length is None or rel + 9 + length > len(buf):
                    head = self.read(base + off, 9)
                    (length,) = _U64.unpack_from(head, 1)
                    record = head + self.read(base + off + 9, length)
                    sizes[cid] = max(sizes.get(cid, 0), length + 9 - _MESSAGE_HEAD)
                    yield self._message(record, 0)
                else:
                    yield self._message(buf, rel)

    def _compressed(self, chunk, entries):
        records = self._decompressed.get(chunk.start_offset)
        if records is None:
            records = self._decompress(chunk)
            if len(self._decompressed) >= _CACHED_CHUNKS:
                self._decompressed.pop(next(iter(self._decompressed)))
            self._decompressed[chunk.start_offset] = records
        for off, _cid in entries:
            yield self._message(records, off)

    def _decompress(self, chunk) -> bytes:
        """The records of a compressed chunk, read whole and CRC-checked."""
        record = self.read(chunk.start_offset, chunk.length)
        if record[0] != OP_CHUNK:
            raise McapError(f"{self.path}: chunk index points at opcode {record[0]}")
        c = _Cursor(record, 9)
        c.u64(), c.u64()
        usize, crc = c.u64(), c.u32()
        compression = c.string()
        data = c.raw(c.u64())
        if compression != "zstd":  # the only compression rubsim writes
            raise McapError(f"{self.path}: chunk compression {compression!r}")
        records = zstandard.ZstdDecompressor().decompress(bytes(data), max_output_size=usize)
        if len(records) != usize or (crc and zlib.crc32(records) != crc):
            raise McapError(f"{self.path}: chunk at {chunk.start_offset}: CRC or size mismatch")
        return records

    def _message(self, buf, off):
        if buf[off] != OP_MESSAGE:
            raise McapError(f"{self.path}: message index points at opcode {buf[off]}")
        (length,) = _U64.unpack_from(buf, off + 1)
        cid, _seq, log_time = struct.unpack_from("<HIQ", buf, off + 9)
        return cid, log_time, memoryview(buf)[off + 9 + 22 : off + 9 + length]
