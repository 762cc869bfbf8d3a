"""The codec: arrays as raw bytes beside a JSON header, typed errors for anything else."""

from __future__ import annotations

import json

import numpy as np
import pytest

from schemas.base import Stamp
from schemas.codec import DecodeError, decode, encode, schema_name
from schemas.perception import Detection, Detections
from schemas.sensors import AudioChunk, CameraIntrinsics, RgbdFrame, ScaleReading


def rgbd(h: int = 48, w: int = 64) -> RgbdFrame:
    rng = np.random.default_rng(0)
    return RgbdFrame(stamp=Stamp(seq=3, frame_id="cam"), camera="table",
                     rgb=rng.integers(0, 255, (h, w, 3), dtype=np.uint8),
                     depth=rng.random((h, w), dtype=np.float32),
                     intrinsics=CameraIntrinsics(width=w, height=h, fx=50, fy=50, cx=w / 2, cy=h / 2))


def test_round_trip_keeps_arrays_bit_exact() -> None:
    frame = rgbd()
    back = decode(encode(frame), RgbdFrame)
    assert np.array_equal(back.rgb, frame.rgb) and back.rgb.dtype == np.uint8
    assert np.array_equal(back.depth, frame.depth)
    assert back.stamp == frame.stamp and back.intrinsics == frame.intrinsics


def test_header_is_small_and_carries_no_array_data() -> None:
    payload = bytes(encode(rgbd(480, 640)))
    arrays = 480 * 640 * 3 + 480 * 640 * 4
    assert len(payload) - arrays < 1024
    assert b'"rgb":{"$nd":0}' in payload[:1024]  # arrays are references, not JSON number lists
    assert schema_name(payload) == "RgbdFrame"


def test_non_contiguous_and_nested_arrays() -> None:
    mask = np.zeros((20, 30), bool)
    mask[5:10, 5:10] = True
    det = Detection(label="lime", score=0.9, mask=mask[:, ::1], box_xyxy=(5, 5, 10, 10), centroid_px=(7, 7))
    dets = Detections(stamp=Stamp(), camera="table", detections=[det, det.model_copy(update={"label": "kiwi"})],
                      model_id="m")
    back = decode(encode(dets), Detections)
    assert [d.label for d in back.detections] == ["lime", "kiwi"]
    assert np.array_equal(back.detections[1].mask, mask)
    audio = AudioChunk(stamp=Stamp(), mic="base", sample_rate=44100, channels=2,
                       pcm=np.arange(200, dtype=np.int16).reshape(2, 100).T)  # a transposed view
    assert np.array_equal(decode(encode(audio), AudioChunk).pcm, audio.pcm)


def test_decoded_arrays_from_bytes_are_read_only_views() -> None:
    back = decode(bytes(encode(rgbd())), RgbdFrame)
    assert not back.rgb.flags.writeable


@pytest.mark.parametrize("payload", [b"", b"nope", b"TXM1", b"TXM1\x05\x00\x00\x00{bad}"])
def test_garbage_is_a_decode_error(payload: bytes) -> None:
    with pytest.raises(DecodeError):
        decode(payload, ScaleReading)


def test_wrong_model_is_a_decode_error() -> None:
    with pytest.raises(DecodeError, match="expected a ScaleReading, got a 'RgbdFrame'"):
        decode(encode(rgbd()), ScaleReading)


def test_truncated_arrays_are_a_decode_error() -> None:
    payload = bytes(encode(rgbd()))
    with pytest.raises(DecodeError, match="truncated"):
        decode(payload[:-100], RgbdFrame)


def test_invalid_content_is_a_decode_error() -> None:
    payload = bytearray(encode(ScaleReading(stamp=Stamp(), scale="s", grams=1.0)))
    text = payload.replace(b'"grams":1.0', b'"grams":"heavy"')
    with pytest.raises(DecodeError, match="invalid ScaleReading"):
        decode(bytes(text), ScaleReading)


def test_models_refuse_inconsistent_arrays() -> None:
    frame = rgbd()
    with pytest.raises(ValueError, match="does not match"):
        RgbdFrame(**{**dict(frame), "depth": np.zeros((3, 3), np.float32)})
    with pytest.raises(ValueError, match="dtype"):
        RgbdFrame(**{**dict(frame), "rgb": frame.rgb.astype(np.float32)})


def test_plain_json_describes_arrays_instead_of_inlining_them() -> None:
    body = json.loads(rgbd().model_dump_json())
    assert body["rgb"] == {"dtype": "uint8", "shape": [48, 64, 3]}
