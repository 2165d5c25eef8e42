"""A checkpoint_*.bin of emdem run (versions 4 to 7) into NumPy arrays: the particles, the walls'
motions and loads, the listed pairs and wall contacts with their springs, and the bonds. The
layout is the one src/emdem/io/output.cpp writes (state()), field by field, little-endian;
the arrays are read-only views of the file's bytes."""
import struct
import zlib

import numpy as np

_MAGIC = b"EMDEMCK"
_TRAILER = b"EMDEMEND"
_OLDEST, _NEWEST = 4, 7


class Checkpoint(dict):
    """The state by name: `step`, `time_s`, `dt_s`, `case_path`, `case_text`, `domain`,
    `particles`, `walls` (a list), `pairs`, `wall_contacts`, `bonds`, `skin_m`; `version`."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError as e:
            raise AttributeError(name) from e


class _Cursor:
    def __init__(self, buf, path):
        self.buf, self.pos, self.path = buf, 0, path

    def need(self, n):
        if self.pos + n > len(self.buf):
            raise ValueError(f"{self.path}: checkpoint is truncated or corrupt")

    def scalar(self, fmt):
        n = struct.calcsize("<" + fmt)
        self.need(n)
        (v,) = struct.unpack_from("<" + fmt, self.buf, self.pos)
        self.pos += n
        return v

    def vec3(self):
        self.need(24)
        v = np.frombuffer(self.buf, "<f8", 3, self.pos)
        self.pos += 24
        return v

    def string(self):
        n = self.scalar("Q")
        self.need(n)
        s = bytes(self.buf[self.pos:self.pos + n])
        self.pos += n
        return s

    def array(self, dtype, width=1):
        """A std::vector of `dtype` (width > 1: of a struct of `width` of them, such as Vec3)."""
        n = self.scalar("Q")
        dt = np.dtype(dtype)
        size = n * width * dt.itemsize
        self.need(size)
        a = np.frombuffer(self.buf, dt, n * width, self.pos)
        self.pos += size
        return a.reshape(n, width) if width > 1 else a


def _motion(c):
    m = {"velocity_m_per_s": c.vec3(), "axis_point_m": c.vec3(), "axis": c.vec3(),
         "angular_velocity_rad_per_s": c.scalar("d"), "servo": bool(c.scalar("B")), "servo_direction": c.vec3()}
    for k in ("target_force_N", "target_force_end_N", "ramp_time_s", "ramp_start_s", "gain_m_per_N_s",
              "max_speed_m_per_s", "approach_speed_m_per_s"):
        m[k] = c.scalar("d")
    return m


def read_checkpoint(path):
    """The state a checkpoint holds. Raises ValueError naming the file when it is not an emdem
    checkpoint of a version this reader knows, or when its length or CRC-32 do not match."""
    with open(path, "rb") as f:
        buf = memoryview(f.read())
    if len(buf) < 8 or bytes(buf[:7]) != _MAGIC or not (ord("0") + _OLDEST <= buf[7] <= ord("0") + _NEWEST):
        raise ValueError(f"{path}: not an emdem checkpoint of versions {_OLDEST}-{_NEWEST}")
    version = buf[7] - ord("0")
    end = len(buf)
    if version >= 6:  # the trailer: mark, length and CRC-32 of everything before it
        if len(buf) < 28 or bytes(buf[-20:-12]) != _TRAILER:
            raise ValueError(f"{path}: checkpoint is truncated or has bytes after its end")
        length, crc = struct.unpack_from("<QI", buf, len(buf) - 12)
        end = len(buf) - 20
        if length != end:
            raise ValueError(f"{path}: checkpoint is truncated or has bytes after its end")
        if zlib.crc32(buf[:end]) != crc:
            raise ValueError(f"{path}: checkpoint is corrupt (its checksum does not match its contents)")
    c = _Cursor(buf[:end], path)
    c.pos = 8
    ck = Checkpoint(version=version)
    ck["case_path"] = c.string().decode()
    ck["case_text"] = c.string().decode()
    ck["step"], ck["time_s"], ck["dt_s"] = c.scalar("q"), c.scalar("d"), c.scalar("d")
    dom = {"lo_m": c.vec3(), "hi_m": c.vec3(), "periodic": [bool(c.scalar("B")) for _ in range(3)]}
    dom["strain_rate_per_s"] = c.vec3() if version >= 5 else np.zeros(3)
    ck["domain"] = dom
    p = {}
    for k in ("x_m", "v_m_per_s", "w_rad_per_s", "f_N", "t_Nm"):
        p[k] = c.array("<f8", 3)
    for k in ("radius_m", "mass_kg", "inv_mass", "inv_inertia"):
        p[k] = c.array("<f8")
    p["material"] = c.array("<i4")
    p["id"] = c.array("<i8")
    walls = []
    for _ in range(c.scalar("Q")):
        w = {"motion": _motion(c), "displacement_m": c.vec3(), "angle_rad": c.scalar("d"),
             "velocity_m_per_s": c.vec3(), "force_N": c.vec3(), "torque_Nm": c.vec3(), "servo_load_N": c.scalar("d")}
        walls.append(w)
    ck["walls"] = walls
    ck["pairs"] = {"row": c.array("<u4"), "j": c.array("<u4"), "spring_m": c.array("<f8", 3), "history": c.array("<f8")}
    ck["wall_contacts"] = {"row": c.array("<u4"), "wall": c.array("<u2"), "triangle": c.array("<i4"),
                           "spring_m": c.array("<f8", 3), "history": c.array("<f8")}
    ck["x_reference_m"] = c.array("<f8", 3)
    ck["wall_travel_m"], ck["displacement_bound_m"] = c.scalar("d"), c.scalar("d")
    if version >= 5:
        ck["cell_stretch"], ck["cell_strain"] = c.vec3(), c.scalar("d")
    ck["skin_m"] = c.scalar("d") if version >= 7 else None  # None: the case's skin
    b = {"a": c.array("<i8"), "b": c.array("<i8"), "parameter_set": c.array("<u2"), "radius_m": c.array("<f8"),
         "normal_force_N": c.array("<f8"), "twisting_moment_Nm": c.array("<f8"), "shear_force_N": c.array("<f8", 3),
         "bending_moment_Nm": c.array("<f8", 3), "broken": c.array("<u1")}
    ck["bonds"] = b
    p["cluster"] = c.array("<i4")
    ck["particles"] = p
    ck["stages"], ck["rig"] = c.string(), c.string()
    if c.pos != len(c.buf):
        raise ValueError(f"{path}: checkpoint has {len(c.buf) - c.pos} bytes after its state")
    return ck
