"""The xarm backend at the SDK boundary: an injected fake `xarm.wrapper` records what the driver asks."""

from __future__ import annotations

import math
import sys
import types

import pytest

from schemas.base import Pose, Vector3
from services.arm.backends import BACKENDS
from services.arm.backends.xarm import XArmConfig, XArmDriver
from services.arm.settings import ArmSettings
from services.core import Conflict, ServiceUnavailable


class FakeXArmAPI:
    """Answers like the SDK: (code, value) tuples, mm and degrees, code 0 for success."""

    instances: list[FakeXArmAPI] = []

    def __init__(self, port: str, is_radian: bool = False) -> None:
        self.port, self.is_radian, self.connected = port, is_radian, True
        self.calls: list[tuple[str, tuple, dict]] = []
        self.position = [350.0, 0.0, 300.0, 180.0, 0.0, 0.0]
        self.set_position_code = 0
        FakeXArmAPI.instances.append(self)

    def _record(self, name: str, *args: object, **kwargs: object) -> int:
        self.calls.append((name, args, kwargs))
        return 0

    def clean_error(self) -> int:
        return self._record("clean_error")

    def motion_enable(self, enable: bool) -> int:
        return self._record("motion_enable", enable=enable)

    def set_mode(self, mode: int) -> int:
        return self._record("set_mode", mode)

    def set_state(self, state: int) -> int:
        return self._record("set_state", state=state)

    def set_position(self, **kwargs: float) -> int:
        self._record("set_position", **kwargs)
        if self.set_position_code == 0:
            self.position = [kwargs[k] for k in ("x", "y", "z", "roll", "pitch", "yaw")]
        return self.set_position_code

    def set_servo_angle(self, **kwargs: object) -> int:
        return self._record("set_servo_angle", **kwargs)

    def emergency_stop(self) -> None:
        self._record("emergency_stop")

    def get_position(self, is_radian: bool = False) -> tuple[int, list[float]]:
        return 0, list(self.position)

    def get_servo_angle(self, is_radian: bool = False) -> tuple[int, list[float]]:
        return 0, [0.0] * 7

    def get_state(self) -> tuple[int, int]:
        return 0, 2

    def disconnect(self) -> None:
        self._record("disconnect")


@pytest.fixture
def fake_sdk(monkeypatch: pytest.MonkeyPatch) -> type[FakeXArmAPI]:
    package, wrapper = types.ModuleType("xarm"), types.ModuleType("xarm.wrapper")
    wrapper.XArmAPI = FakeXArmAPI
    package.wrapper = wrapper
    monkeypatch.setitem(sys.modules, "xarm", package)
    monkeypatch.setitem(sys.modules, "xarm.wrapper", wrapper)
    FakeXArmAPI.instances.clear()
    return FakeXArmAPI


def driver() -> XArmDriver:
    return XArmDriver(ArmSettings(backend="xarm", xarm_ip="10.0.0.7"), XArmConfig())


def test_the_registry_pairs_a_config_with_a_driver() -> None:
    assert set(BACKENDS) >= {"sim", "xarm"} and BACKENDS["xarm"].config is XArmConfig


async def test_missing_sdk_fails_at_start_naming_it(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "xarm", None)  # import of xarm raises ImportError
    with pytest.raises(ServiceUnavailable, match="xarm-python-sdk"):
        await driver().start()


async def test_unreachable_robot_fails_at_start_naming_the_address(fake_sdk: type[FakeXArmAPI],
                                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    original = FakeXArmAPI.__init__

    def offline(self: FakeXArmAPI, *args: object, **kwargs: object) -> None:
        original(self, *args, **kwargs)
        self.connected = False

    monkeypatch.setattr(FakeXArmAPI, "__init__", offline)
    with pytest.raises(ServiceUnavailable, match="10.0.0.7"):
        await driver().start()


async def test_moves_are_blocking_sdk_calls_in_mm_and_degrees(fake_sdk: type[FakeXArmAPI]) -> None:
    arm = driver()
    await arm.start()
    api = fake_sdk.instances[0]
    assert api.port == "10.0.0.7"
    assert [c[0] for c in api.calls[:4]] == ["clean_error", "motion_enable", "set_mode", "set_state"]
    assert arm.latest is not None and arm.latest.tcp.position.x == pytest.approx(0.35)

    reached = await arm.move(Pose(position=Vector3(x=-0.2, y=-0.4, z=0.1)), 0.1, tool_down=True)
    kwargs = next(c for c in reversed(api.calls) if c[0] == "set_position")[2]
    assert kwargs["wait"] is True and kwargs["speed"] == pytest.approx(100.0)  # mm/s
    assert (kwargs["x"], kwargs["y"], kwargs["z"]) == pytest.approx((-200.0, -400.0, 100.0))
    assert abs(kwargs["roll"]) == pytest.approx(180.0) and kwargs["pitch"] == pytest.approx(0.0, abs=1e-6)
    assert reached.position.z == pytest.approx(0.1)
    assert kwargs["mvacc"] == pytest.approx(2000.0)  # mm/s², the SDK's default unless a move asks for more
    await arm.move(Pose(position=Vector3(x=-0.2, y=-0.4, z=0.2)), 0.5, tool_down=True, accel_mps2=3.0)
    assert next(c for c in reversed(api.calls) if c[0] == "set_position")[2]["mvacc"] == pytest.approx(3000.0)
    # the tool points down: its z axis is the base's −z
    q = reached.orientation
    assert 1 - 2 * (q.x * q.x + q.y * q.y) == pytest.approx(-1.0, abs=1e-6)

    await arm.home()
    home = next(c for c in api.calls if c[0] == "set_servo_angle")[2]
    assert home["wait"] is True and home["is_radian"] is True and len(home["angle"]) == 6

    api.set_position_code = 9
    with pytest.raises(Conflict, match="code 9"):
        await arm.move(Pose(position=Vector3(x=0.3, y=0.0, z=0.3)), 0.1, tool_down=True)

    await arm.halt(emergency=True)
    assert api.calls[-1][0] == "emergency_stop"
    await arm.release()  # an e-stopped xArm needs its error cleared and its motors enabled again
    assert [c[0] for c in api.calls[-4:]] == ["clean_error", "motion_enable", "set_mode", "set_state"]
    await arm.close()
    assert api.calls[-1][0] == "disconnect"
    assert math.isfinite(arm.now())


async def test_xarm_backend_needs_an_address(fake_sdk: type[FakeXArmAPI]) -> None:
    driver = XArmDriver(ArmSettings(backend="xarm"), XArmConfig())
    with pytest.raises(ServiceUnavailable, match="TACTEX_ARM_XARM_IP"):
        await driver.start()
