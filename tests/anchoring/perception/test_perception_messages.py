"""The /anchoring/percepts message codec."""

from __future__ import annotations

import copy
import json
from typing import Any

import numpy as np
import pytest

from anchoring.errors import InvalidAnchorError
from anchoring.model import ColorName, SizeName
from anchoring.perception import Pipeline
from anchoring.perception.messages import (
    TOPIC,
    decode_message,
    encode_message,
    publish_op,
)
from anchoring.sim.scenes import pipeline_config, random_scene, render


def _message() -> dict[str, Any]:
    hist = [0.0] * 256
    hist[5] = 0.75
    hist[200] = 0.25
    return {
        "header": {"stamp": {"sec": 1_700_000_000, "nanosec": 250_000_000}, "frame_id": "map"},
        "percepts": [
            {
                "class": "Coffee Mug",
                "synset": "coffee_mug.n.01",
                "probability": 0.8,
                "position": {"x": 0.5, "y": -0.1, "z": 0.8},
                "extent": {"x": 0.09, "y": 0.08, "z": 0.1},
                "color_histogram": hist,
                "fsum": [0.5] * 256,
                "color": "Red",
                "size": "small",
                "location": "table",
                "top_k": [{"class": "cup", "synset": "cup.n.01", "probability": 0.1}],
                "unknown_field": "ignored",
            },
            {
                "position": {"x": 0, "y": 0, "z": 1},
                "extent": {"x": 0.1, "y": 0.1, "z": 0.1},
                "color_histogram": hist,
                "fsum": [0] * 256,
            },
        ],
    }


def test_decode_a_message() -> None:
    msg = decode_message(_message())
    assert msg.stamp == pytest.approx(1_700_000_000.25)
    assert msg.frame_id == "map"
    first, second = msg.percepts
    assert first.category == "coffee_mug"
    assert first.synset == "coffee_mug.n.01"
    assert first.color is ColorName.RED
    assert first.size is SizeName.SMALL
    assert first.location == "table"
    assert first.color_histogram.shape == (16, 4, 4)
    assert first.color_histogram[0, 1, 1] == 0.75
    assert first.fsum.shape == (32, 8)
    assert first.top_k[0].category == "cup"
    assert second.category == ""
    assert second.probability == 0.0
    assert second.color is None


@pytest.mark.parametrize(
    ("stamp", "seconds"),
    [({"secs": 10, "nsecs": 500_000_000}, 10.5), (12.25, 12.25), (None, 0.0)],
)
def test_stamp_conventions(stamp: object, seconds: float) -> None:
    doc = _message()
    doc["header"]["stamp"] = stamp
    assert decode_message(doc).stamp == pytest.approx(seconds)


def _broken(path: tuple[Any, ...], value: Any) -> dict[str, Any]:
    doc = copy.deepcopy(_message())
    target: Any = doc
    for key in path[:-1]:
        target = target[key]
    if value is KeyError:
        del target[path[-1]]
    else:
        target[path[-1]] = value
    return doc


@pytest.mark.parametrize(
    ("path", "value", "message"),
    [
        (("percepts",), "nope", "percepts: expected a list"),
        (("percepts", 0, "position"), KeyError, r"percepts\[0\]: missing 'position'"),
        (("percepts", 0, "position", "y"), "1", r"percepts\[0\].position.y: expected a number"),
        (("percepts", 0, "position", "z"), float("inf"), "finite"),
        (("percepts", 0, "extent", "x"), -1, "must not be negative"),
        (
            ("percepts", 1, "color_histogram"),
            [0.1] * 255,
            r"percepts\[1\].color_histogram: expected 256",
        ),
        (("percepts", 0, "color_histogram", 7), 0.5, "must sum to 1"),
        (("percepts", 0, "color_histogram", 7), -0.0001, "must not be negative"),
        (("percepts", 0, "fsum", 3), 1.5, r"fsum: entries must be in \[0, 1\]"),
        (("percepts", 0, "probability"), 2, r"probability: must be in \[0, 1\]"),
        (("percepts", 0, "color"), "mauve", "'mauve' is not one of white, gray"),
        (("percepts", 0, "size"), "enormous", "not one of tiny, small"),
        (("percepts", 0, "class"), "mug!", "invalid category"),
        (
            ("percepts", 0, "top_k"),
            [{"synset": "x"}],
            r"top_k\[0\]: expected an object with 'class'",
        ),
        (("header", "frame_id"), 3, "header.frame_id: expected a string"),
        (("header", "stamp"), "noon", "header.stamp"),
        (("partition",), 7, "partition: expected a string"),
        (("partition",), "x" * 201, "at most 200 characters"),
    ],
)
def test_invalid_messages_name_the_field(path: tuple[Any, ...], value: Any, message: str) -> None:
    with pytest.raises(InvalidAnchorError, match=message):
        decode_message(_broken(path, value))


@pytest.mark.parametrize(("partition", "expected"), [(None, ""), (" kitchen ", "kitchen")])
def test_a_message_may_name_its_partition(partition: str | None, expected: str) -> None:
    doc = _message()
    if partition is not None:
        doc["partition"] = partition
    assert decode_message(doc).partition == expected
    encoded = encode_message(decode_message(doc).percepts, stamp=1.0, partition=expected)
    assert decode_message(encoded).partition == expected


def test_not_an_object() -> None:
    with pytest.raises(InvalidAnchorError, match="msg: expected an object"):
        decode_message([1, 2])


def test_pipeline_percepts_round_trip_through_json() -> None:
    scene = random_scene(np.random.default_rng(8), 6)
    percepts = Pipeline(pipeline_config(scene.camera)).process(render(scene, seed=8).frame)
    op = publish_op(percepts, stamp=3.5, frame_id="camera")
    assert op["op"] == "publish"
    assert op["topic"] == TOPIC
    back = decode_message(json.loads(json.dumps(op["msg"])))
    assert back.stamp == 3.5
    assert len(back.percepts) == len(percepts)
    for a, p in zip(back.percepts, percepts, strict=True):
        np.testing.assert_allclose(a.position, p.position, atol=1e-9)
        np.testing.assert_allclose(a.color_histogram, p.color_histogram, atol=1e-5)
        np.testing.assert_allclose(a.fsum, p.fsum, atol=1e-6)
        assert (a.color, a.size) == (p.color, p.size)


def test_encode_keeps_classes() -> None:
    msg = decode_message(_message())
    again = decode_message(encode_message(msg.percepts, stamp=msg.stamp, frame_id="map"))
    assert again.percepts[0].category == "coffee_mug"
    assert again.percepts[0].top_k == msg.percepts[0].top_k
    assert again.stamp == pytest.approx(msg.stamp)
