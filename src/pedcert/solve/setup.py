"""The deck's own setup keywords, honoured (``pedcert solve``) instead of only reported.

Honoured: *CONTACT_FORCE_TRANSDUCER_PENALTY[_ID] (part / part-set sides: a force output, see
``_Setup.transducer``), *CONTROL_TERMINATION,
*CONTROL_TIMESTEP (TSSFAC, DT2MS < 0, LCTM constant: the kernel's
maximum step; without it the kernel default 1e-3 ms), *CONTROL_CONTACT
(SLSFAC, RWPNAL, SFRIC/DFRIC/EDC defaults), *CONTACT_AUTOMATIC_SURFACE_TO_SURFACE[_ID|_TITLE]
(SOFT 0/2, FS, FD, DC, VDC, SFS=SFM, SST/MST as the
side's shell contact thickness, part / part-set / segment-set sides),
*RIGIDWALL_PLANAR[_ID], *CONTROL_BULK_VISCOSITY (TYPE 1: solids; without it LS-DYNA's defaults
Q1 = 1.5, Q2 = 0.06, as in the kernel), *CONTROL_SOLID PSFAIL (the set's solids are deleted when
their volume or Jacobian turns non-positive; their nodal mass stays, channels hexa_eroded[_mass]),
*INITIAL_VELOCITY, *INITIAL_VELOCITY_GENERATION, *INITIAL_VELOCITY_RIGID_BODY, *LOAD_BODY_X/Y/Z
(constant curves), *BOUNDARY_SPC_NODE/_SET, *BOUNDARY_PRESCRIBED_MOTION_RIGID (zero velocity:
the DOF is held), *DATABASE_NODOUT/RCFORC/GLSTAT/MATSUM (one common DT = the sampling interval).
Every other setup keyword, and every field value the kernel cannot honour, is a DeckError naming
file and line. Records are applied in deck order; a later initial velocity overrides an earlier one.

Mappings (pedcert choices, stated so a reader of the deck knows what ran):

* contact SOFT=2: kernel f_s = SLSFAC * SFS (LS-DYNA: k = 0.5 SLSFAC SFS m1 m2/(m1+m2)/dt^2);
  SOFT=0: f_si = SLSFAC * SFS with the bulk modulus of each side's material. The kernel's two-pass
  contact is symmetric, so SFS must equal SFM. SBOPT, DEPTH, BSORT, MAXPAR (search settings) do not
  change the kernel's own search.
* *LOAD_BODY_Z with a = sf * curve: LS-DYNA's base acceleration, so the body force points along -z
  (gravity is written +9.81e-3 mm/ms^2); the kernel takes constant gravity only.
* *RIGIDWALL_PLANAR: the kernel's wall is a penalty wall on every node of its set, f_s = |RWPNAL| * RWKSF
  (*CONTROL_CONTACT). That is LS-DYNA's RWPNAL < 0. RWPNAL > 0 (LS-DYNA: penalty on rigid-body nodes,
  constraint on the others) runs with a note; RWPNAL = 0 (LS-DYNA's default constraint wall, which does
  not hold rigid-body nodes) runs as f_s = 0.1 * RWKSF with a note when the set has no rigid-body node
  and is refused when it has one. FRIC = FS = FD.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from pedcert.deck import DeckError, Record
from pedcert.fe.contact import DEFAULT_SCALE, ContactBlock, ForceGroup, Interface, Surface
from pedcert.fe.materials import MaterialTable
from pedcert.fe.model import Control, FEModel
from pedcert.fe.rigid import DOFS, RigidBodies
from pedcert.fe.rigidwall import RigidWall, RigidWallBlock
from pedcert.solve.compile import err, material_name, require_default

DATABASES = ("NODOUT", "RCFORC", "GLSTAT", "MATSUM")


@dataclass
class ExtraNodeFields:
    """Kernel node/control fields FEModel has no attribute for (rotational SPCs, DTMIN)."""

    fixed_rot: np.ndarray | None = None  # (n, 3) int
    dt_abort_ratio: float | None = None

    def fields(self, model) -> dict[str, np.ndarray]:
        f = {}
        if self.fixed_rot is not None and self.fixed_rot.any():
            f["node_fixed_rot"] = np.ascontiguousarray(self.fixed_rot, dtype=np.int64)
        if self.dt_abort_ratio is not None:
            f["control_dt_abort_ratio"] = np.float64(self.dt_abort_ratio)
        return f


def base_keyword(rec: Record) -> str:
    """The keyword of a record without its _TITLE / _ID option (the name its handler is filed under)."""
    k = rec.keyword.upper()
    for opt in ("_TITLE", "_ID"):
        if k.endswith(opt):
            k = k[: -len(opt)]
    return k


def _constant(deck, lcid: int, rec, what: str) -> float:
    c = deck.curves.get(int(lcid))
    if c is None:
        raise err(rec, f"{what}: curve {lcid} is not defined")
    y = np.asarray(c.y, float)
    if not np.all(y == y[0]):
        raise err(rec, f"{what}: curve {lcid} varies in time; the kernel takes constant values only")
    return float(y[0])


class _Setup:
    def __init__(self, c, model: FEModel, bodies: RigidBodies):
        self.c, self.deck, self.model, self.bodies = c, c.deck, model, bodies
        n = len(c.x)
        self.v = np.zeros((n, 3))
        self.fixed = np.zeros((n, 3), bool)
        self.fixed_rot = np.zeros((n, 3), np.int64)
        self.gravity = np.zeros(3)
        self.control: dict = {}
        self.cc: Record | None = None
        self.control_solid: Record | None = None
        self.contacts: list[Record] = []
        self.transducers: list[Record] = []
        self.walls: list[Record] = []
        self.dt_out: tuple[float, Record] | None = None
        self.body_v_set = [False] * len(bodies.bodies)

    # --------------------------------------------------------------- helpers
    def nset_rows(self, sid: int, rec) -> np.ndarray:
        if sid == 0:
            return np.arange(len(self.c.x))
        s = self.deck.nsets.get(int(sid))
        if s is None:
            raise err(rec, f"node set {sid} is not defined")
        return self.c.rows(s.ids, rec, f"node set {sid}")

    def rigid_body(self, pid: int, rec) -> int:
        if pid not in self.c.part_body:
            raise err(rec, f"part {pid} is not a *MAT_RIGID part")
        return self.c.part_body[pid]

    def part_nodes(self, pids, rec) -> np.ndarray:
        rows = []
        for pid in pids:
            if pid not in self.c.part_row:
                raise err(rec, f"part {pid} is not defined")
            rows += [
                self.c.shell_rows[self.c.shells(pid)].ravel(),
                self.c.solid_rows[self.c.solids(pid)].ravel(),
            ]
        return np.unique(np.concatenate(rows)) if rows else np.zeros(0, np.int64)

    # --------------------------------------------------------------- keywords
    def apply(self, rec: Record) -> None:
        k = base_keyword(rec)
        if k == "CONTROL_TERMINATION":
            if float(rec["endtim"]) <= 0:
                raise err(rec, "ENDTIM must be > 0")
            require_default(rec, {"endeng": 0.0, "endmas": 1e8, "nosol": 0})
            self.control["t_end"] = float(rec["endtim"])
            if int(rec.get("endcyc", 0)) > 0:
                self.control["max_steps"] = int(rec["endcyc"])
            if float(rec.get("dtmin", 0.0)) > 0:
                self.control["dt_abort_ratio"] = float(rec["dtmin"])
        elif k == "CONTROL_TIMESTEP":
            require_default(
                rec,
                {
                    "dtinit": 0.0,
                    "isdo": 0,
                    "tslimt": 0.0,
                    "erode": 0,
                    "ms1st": 0,
                    "dt2msf": 0.0,
                    "dt2mslc": 0,
                    "imscl": 0,
                    "rmscl": 0.0,
                },
            )
            tssfac = float(rec.get("tssfac", 0.9)) or 0.9
            if not 0.0 < tssfac <= 1.0:
                raise err(rec, f"TSSFAC = {tssfac:g}: the kernel takes 0 < TSSFAC <= 1 (larger diverge)")
            self.control["tssfac"] = tssfac
            if int(rec.get("lctm", 0)):
                # LS-DYNA: LCTM is a curve of the maximum time step against time; the kernel takes one bound
                dt_max = _constant(self.deck, rec["lctm"], rec, "LCTM")
                if not dt_max > 0:
                    raise err(rec, f"LCTM: the maximum time step {dt_max:g} must be > 0")
                self.control["dt_max"] = dt_max
            dt2ms = float(rec.get("dt2ms", 0.0))
            if dt2ms > 0:
                raise err(
                    rec,
                    "DT2MS > 0 (scale every element) is not supported; DT2MS < 0 scales only the "
                    "elements below |DT2MS| * TSSFAC",
                )
            if dt2ms < 0:
                self.control["dt_mass_scale"] = -dt2ms * tssfac
                self.c.report.mass_scaling = True
        elif k == "CONTROL_CONTACT":
            require_default(
                rec,
                {
                    "shlthk": 0,
                    "thkchg": 0,
                    "enmass": 0,
                    "usrstr": 0,
                    "usrfrc": 0,
                    "interm": 0,
                    "ssthk": 0,
                    "ecdt": 0,
                    "tiedprj": 0,
                    "vfc": 0.0,
                    "th": 0.0,
                    "th_sf": 0.0,
                    "pen_sf": 0.0,
                    "ignore": 0,
                    "skiprwg": 0,
                    "spotstp": 0,
                    "spotdel": 0,
                    "spothin": 0.0,
                },
            )
            if int(rec.get("penopt", 1)) not in (0, 1):
                raise err(rec, f"PENOPT={rec['penopt']} is not supported; 1 (the default)")
            self.cc = rec
        elif k in ("CONTACT_AUTOMATIC_SURFACE_TO_SURFACE", "CONTACT_AUTOMATIC_SINGLE_SURFACE"):
            self.contacts.append(rec)
        elif k == "CONTROL_BULK_VISCOSITY":
            require_default(rec, {"btype": 0})
            if int(rec.get("type", 1)) != 1:
                raise err(
                    rec,
                    f"TYPE={rec['type']}: the kernel applies bulk viscosity to solids with its work in the "
                    "internal energy (TYPE = 1, LS-DYNA's default)",
                )
            q1, q2 = float(rec.get("q1", 1.5)), float(rec.get("q2", 0.06))
            if q1 < 0 or q2 < 0:
                raise err(rec, f"Q1={q1:g}, Q2={q2:g}: the coefficients must be >= 0")
            self.control["bulk_q1"], self.control["bulk_q2"] = q1, q2
        elif k == "CONTROL_SOLID":
            if self.control_solid is not None:
                first = self.control_solid
                raise err(
                    rec,
                    f"a second *CONTROL_SOLID (the first is at {first.file}:{first.line}): a model has one, "
                    "so a PSFAIL set must hold every part whose solids may be deleted",
                )
            self.control_solid = rec
            require_default(rec, {"esort": 0, "fmatrx": 0, "icoh": 0, "tet13k": 0})
            psfail = int(rec.get("psfail", 0))
            if psfail:
                s = self.deck.psets.get(psfail)
                if s is None:
                    raise err(rec, f"PSFAIL: part set {psfail} is not defined")
                table = next(st for st in self.model.stages if isinstance(st, MaterialTable))
                for pid in (int(p) for p in s.ids):
                    if pid not in self.c.part_row:
                        raise err(rec, f"PSFAIL: part {pid} of part set {psfail} is not defined")
                    row = self.c.part_row[pid]
                    table.parts[row] = dataclasses.replace(table.parts[row], erode=True)
        elif k == "CONTACT_FORCE_TRANSDUCER_PENALTY":
            self.transducers.append(rec)
        elif k == "RIGIDWALL_PLANAR":
            self.walls.append(rec)
        elif k == "INITIAL_VELOCITY":
            self.initial_velocity(rec)
        elif k == "INITIAL_VELOCITY_GENERATION":
            self.initial_velocity_generation(rec)
        elif k == "INITIAL_VELOCITY_RIGID_BODY":
            b = self.rigid_body(int(rec["pid"]), rec)
            body = self.bodies.bodies[b]
            body.velocity = tuple(float(rec[a]) for a in ("vx", "vy", "vz"))
            body.angular_velocity = tuple(float(rec[a]) for a in ("vxr", "vyr", "vzr"))
        elif k in ("LOAD_BODY_X", "LOAD_BODY_Y", "LOAD_BODY_Z"):
            require_default(rec, {"lciddr": 0, "cid": 0})
            if not int(rec["lcid"]):
                raise err(rec, "LCID is required")
            a = _constant(self.deck, rec["lcid"], rec, "LCID") * float(rec.get("sf", 1.0))
            self.gravity["XYZ".index(k[-1])] -= a  # base acceleration: the body force opposes it
        elif k in ("BOUNDARY_SPC_NODE", "BOUNDARY_SPC_SET"):
            require_default(rec, {"cid": 0})
            rows = (
                self.c.rows([rec["nid"]], rec, "NID")
                if k.endswith("NODE")
                else self.nset_rows(int(rec["nsid"]), rec)
            )
            if k.endswith("SET") and int(rec["nsid"]) == 0:
                raise err(rec, "NSID is required")
            if np.any(self.c.node_body[rows] >= 0):
                raise err(rec, "SPC on a rigid-body node; constrain the body (*MAT_RIGID CMO/CON1/CON2)")
            for j, a in enumerate(("dofx", "dofy", "dofz")):
                if int(rec.get(a, 0)):
                    self.fixed[rows, j] = True
            for j, a in enumerate(("dofrx", "dofry", "dofrz")):
                if int(rec.get(a, 0)):
                    self.fixed_rot[rows, j] = 1
        elif k == "BOUNDARY_PRESCRIBED_MOTION_RIGID":
            self.prescribed_rigid(rec)
        elif k.startswith("DATABASE_") and k[len("DATABASE_") :] in DATABASES:
            require_default(rec, {"lcur": 0})
            dt = float(rec["dt"])
            if not dt > 0:
                raise err(rec, "DT must be > 0")
            if self.dt_out is not None and dt != self.dt_out[0]:
                first = self.dt_out[1]
                raise err(
                    rec,
                    f"DT={dt:g} differs from DT={self.dt_out[0]:g} at {first.file}:{first.line}; the kernel "
                    "samples every output at one interval",
                )
            self.dt_out = (dt, rec)
            self.c.report.outputs[k[len("DATABASE_") :].lower()] = dt
        else:
            raise err(rec, f"*{rec.keyword} is not honoured by pedcert solve (pass --ignore {k} to skip it)")

    def initial_velocity(self, rec: Record) -> None:
        require_default(rec, {"boxid": 0, "icid": 0})
        v = np.array([float(rec[a]) for a in ("vx", "vy", "vz")])
        w = np.array([float(rec[a]) for a in ("vxr", "vyr", "vzr")])
        rows = self.nset_rows(int(rec["nsid"]), rec)
        ex = self.nset_rows(int(rec["nsidex"]), rec) if int(rec.get("nsidex", 0)) else np.zeros(0, np.int64)
        groups = [(np.setdiff1d(rows, ex), v, w)]
        if ex.size:
            groups.append(
                (
                    ex,
                    np.array([float(rec[a]) for a in ("vxe", "vye", "vze")]),
                    np.array([float(rec[a]) for a in ("vxre", "vyre", "vzre")]),
                )
            )
        for sel, vv, ww in groups:
            self.set_node_velocity(sel, lambda x, vv=vv: np.broadcast_to(vv, x.shape), vv, ww, rec)

    def initial_velocity_generation(self, rec: Record) -> None:
        require_default(rec, {"ivatn": 0, "icid": 0, "phase": 0})
        styp, sid = int(rec["styp"]), int(rec["id"])
        if styp == 1:
            s = self.deck.psets.get(sid)
            if s is None:
                raise err(rec, f"part set {sid} is not defined")
            pids = [int(p) for p in s.ids]
        elif styp == 2:
            pids = [sid]
        elif styp == 3:
            pids = None
        else:
            raise err(rec, f"STYP={styp}: expected 1 (part set), 2 (part) or 3 (node set)")
        v = np.array([float(rec[a]) for a in ("vx", "vy", "vz")])
        omega = float(rec.get("omega", 0.0))
        nrm = np.array([float(rec[a]) for a in ("nx", "ny", "nz")])
        if omega != 0.0:
            if not np.linalg.norm(nrm) > 0:
                raise err(rec, "OMEGA needs a rotation axis NX, NY, NZ")
            nrm = nrm / np.linalg.norm(nrm)
        xc = np.array([float(rec[a]) for a in ("xc", "yc", "zc")])
        wvec = omega * nrm

        def field(x):
            return v + np.cross(wvec, x - xc)

        if pids is None:
            rows = self.nset_rows(sid, rec)
            self.set_node_velocity(rows, field, v, wvec, rec, about=xc)
            return
        rigid = [p for p in pids if p in self.c.part_body]
        rows = self.part_nodes([p for p in pids if p not in self.c.part_body], rec)
        rows = rows[self.c.node_body[rows] < 0]
        self.v[rows] = field(self.c.x[rows])
        for b in sorted({self.c.part_body[p] for p in rigid}):
            body = self.bodies.bodies[b]
            body.velocity = tuple(field(np.asarray(body.cog, float)).tolist())
            body.angular_velocity = tuple(wvec.tolist())

    def set_node_velocity(self, rows, field, v, w, rec, about=None) -> None:
        """Velocity field on node rows; a rigid body in the set takes it at its CoG (whole bodies only)."""
        nb = self.c.node_body[rows]
        free = rows[nb < 0]
        if free.size and np.any(w != 0) and about is None:
            raise err(rec, "VXR/VYR/VZR on deformable nodes: the kernel has no initial nodal spin")
        self.v[free] = field(self.c.x[free])
        for b in np.unique(nb[nb >= 0]):
            body = self.bodies.bodies[int(b)]
            members = np.asarray(body.nodes)
            if not np.isin(members, rows).all():
                raise err(
                    rec,
                    f"the node set holds only some nodes of rigid body {int(b)} (parts "
                    f"{self.c.report.body_parts[int(b)]}); give the whole body or use "
                    "*INITIAL_VELOCITY_RIGID_BODY",
                )
            cog = np.asarray(body.cog, float)
            body.velocity = (
                tuple(np.asarray(field(cog[None]))[0].tolist()) if about is not None else tuple(v.tolist())
            )
            body.angular_velocity = tuple(np.asarray(w, float).tolist())

    def prescribed_rigid(self, rec: Record) -> None:
        require_default(rec, {"vid": 0, "death": 1e28, "birth": 0.0})
        b = self.rigid_body(int(rec["pid"]), rec)
        if int(rec.get("vad", 0)) != 0:
            raise err(rec, f"VAD={rec['vad']}: only 0 (velocity) is supported")
        dof = int(rec["dof"])
        names = {1: "x", 2: "y", 3: "z", 5: "rx", 6: "ry", 7: "rz"}
        if dof not in names:
            raise err(rec, f"DOF={dof}: expected 1, 2, 3 (translation) or 5, 6, 7 (rotation)")
        value = (
            _constant(self.deck, rec["lcid"], rec, "LCID") * float(rec.get("sf", 1.0))
            if int(rec["lcid"])
            else 0.0
        )
        if value != 0.0:
            raise err(
                rec,
                "a non-zero prescribed rigid-body velocity is not supported by the kernel; a zero "
                "velocity (the DOF held) is",
            )
        body = self.bodies.bodies[b]
        body.fixed = tuple(sorted(set(body.fixed) | {names[dof]}, key=DOFS.index))

    # --------------------------------------------------------------- contacts and walls
    def surface(self, sid: int, styp: int, rec, soft: int, allow_all: bool = False) -> Surface:
        d, c = self.deck, self.c
        if allow_all and sid == 0:
            pids = [p for p in c.part_row if p in c.shell_of or p in c.solid_of]
            styp = -1
        elif styp == 0:
            s = d.ssets.get(sid)
            if s is None:
                raise err(rec, f"segment set {sid} is not defined")
            if soft == 0:
                raise err(rec, "SOFT=0 needs part or part-set sides (the penalty needs each side's material)")
            return Surface(c.rows(np.asarray(s.ids).reshape(-1, 4), rec, f"segment set {sid}"))
        if styp == 2:
            s = d.psets.get(sid)
            if s is None:
                raise err(rec, f"part set {sid} is not defined")
            pids = [int(p) for p in s.ids]
        elif styp == 3:
            pids = [sid]
        elif styp != -1:
            raise err(rec, f"set type {styp}: expected 0 (segment set), 2 (part set) or 3 (part)")
        return self.surface_of_parts(pids, rec, soft)

    def surface_of_parts(self, pids, rec, soft: int) -> Surface:
        c = self.c
        surf = None
        for pid in pids:
            if pid not in c.part_row:
                raise err(rec, f"part {pid} is not defined")
            k = self.bulk_modulus(pid, rec) if soft == 0 else None
            row = c.part_row[pid]
            sel = c.shells(pid)
            parts = []
            if sel.size:
                parts.append(Surface.from_shells(c.shell_rows[sel], c.x, c.shell_t[sel], row, k))
            sel = c.solids(pid)
            if sel.size:
                parts.append(Surface.from_hexa_faces(c.solid_rows[sel], c.x, row, k))
            for p in parts:
                surf = p if surf is None else surf + p
        if surf is None:
            raise err(rec, f"contact side of parts {list(pids)} has no shell or solid elements")
        return surf

    def bulk_modulus(self, pid: int, rec) -> float:
        mat = self.deck.materials[self.deck.parts[pid].mid]
        e, nu = float(mat.get("e", 0.0)), float(mat.get("pr", 0.0))
        if material_name(mat.keyword).startswith("MAT_FU_CHANG_FOAM"):
            # No lateral coupling; KCON (ED in older manuals), when given, sets the sound speed.
            nu = 0.0
            if float(mat.get("kcon", 0.0)) > 0.0:
                e = float(mat["kcon"])
        if material_name(mat.keyword) == "MAT_LOW_DENSITY_FOAM":
            # No lateral coupling; KCON, when given, is the foam's contact stiffness (LS-DYNA MAT_057).
            # Without it LS-DYNA takes the curve's largest slope, the kernel E (a reading difference).
            nu = 0.0
            if float(mat.get("kcon", 0.0)) > 0.0:
                e = float(mat["kcon"])
        if not e > 0:
            raise err(mat, f"SOFT=0 contact on part {pid} needs its material's E > 0")
        return e / (3.0 * (1.0 - 2.0 * nu))

    def contact(self, rec: Record, number: int) -> Interface:
        require_default(
            rec,
            {
                "sboxid": 0,
                "mboxid": 0,
                "vc": 0.0,
                "penchk": 0,
                "bt": 0.0,
                "dt": 1e20,
                "sfst": 1.0,
                "sfmt": 1.0,
                "fsf": 1.0,
                "vsf": 1.0,
                "lcidab": 0,
                "frcfrq": 1,
                "penmax": 0.0,
                "thkopt": 0,
                "shlthk": 0,
                "snlog": 0,
                "isym": 0,
                "i2d3d": 0,
                "sldthk": 0.0,
                "sldstf": 0.0,
                "igap": 1,
                "ignore": 0,
                "dprfac": 0.0,
                "dtstif": 0.0,
                "edgek": 0.0,
                "flangl": 0.0,
                "cid_rcf": 0,
            },
        )
        soft = int(rec.get("soft", 0))
        if soft not in (0, 2):
            raise err(
                rec,
                f"SOFT={soft}: the kernel implements SOFT=0 (standard penalty) and SOFT=2 (segment-based)",
            )
        sfs, sfm = float(rec.get("sfs", 1.0)), float(rec.get("sfm", 1.0))
        if sfs != sfm:
            raise err(
                rec,
                f"SFS={sfs} and SFM={sfm} differ; the kernel's symmetric two-pass contact takes one scale",
            )
        cc = self.cc
        slsfac = float(cc.get("slsfac", 0.1)) if cc is not None else 0.1
        slsfac = slsfac or 0.1
        scale = slsfac * sfs
        fs, fd, dc = (float(rec.get(a, 0.0)) for a in ("fs", "fd", "dc"))
        if cc is not None and fs == 0.0:
            fs, fd, dc = float(cc.get("sfric", 0.0)), float(cc.get("dfric", 0.0)), float(cc.get("edc", 0.0))
        vdc = float(rec.get("vdc", 0.0))
        if base_keyword(rec) == "CONTACT_AUTOMATIC_SINGLE_SURFACE":
            # The kernel's contact rejects a segment on both sides of one interface (no
            # self-contact search yet), so this keyword cannot be honoured.
            raise err(
                rec,
                "self-contact is not supported by the kernel; use "
                "*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE between the parts that should touch",
            )
        a = contact_thickness(self.surface(int(rec["ssid"]), int(rec["sstyp"]), rec, soft), rec, "sst")
        b = contact_thickness(self.surface(int(rec["msid"]), int(rec["mstyp"]), rec, soft), rec, "mst")
        self.c.report.note(
            "contact search settings SBOPT, DEPTH, BSORT, MAXPAR do not change the kernel's search"
        )
        return Interface(
            f"C{number}",
            a,
            b,
            fs=fs,
            fd=fd,
            dc=dc,
            vdc=vdc,
            soft=soft,
            sfs=scale,
            penalty_scale=scale,
        )

    def side_parts(self, sid: int, styp: int, rec) -> list[int] | None:
        """Part ids of a contact side (None: a segment set or 'all parts')."""
        if styp == 3:
            return [int(sid)]
        if styp == 2:
            s = self.deck.psets.get(int(sid))
            if s is None:
                raise err(rec, f"part set {sid} is not defined")
            return [int(p) for p in s.ids]
        return None

    def transducer(self, rec: Record, number: int, block: ContactBlock) -> ForceGroup:
        """*CONTACT_FORCE_TRANSDUCER_PENALTY -> a kernel force group ``force_T<cid>``.

        LS-DYNA's transducer adds no force: it sums the forces that the other contacts put on its
        slave side, restricted to those against its master side when one is given. The kernel's
        force group sums an interface's force on a subset of that interface's slave (side A) nodes,
        so the slave must be parts on the slave side of the contacts it measures, and each measured
        contact's master side must lie wholly inside the transducer's master (or wholly outside:
        then that contact is not measured).
        """
        require_default(rec, {"sboxid": 0, "mboxid": 0})
        cid = int(rec.get("cid", 0)) or number
        s_parts = self.side_parts(int(rec["ssid"]), int(rec["sstyp"]), rec)
        if s_parts is None:
            raise err(rec, "the transducer's slave side must be a part (SSTYP 3) or a part set (SSTYP 2)")
        m_parts = None
        if int(rec.get("msid", 0)):
            m_parts = self.side_parts(int(rec["msid"]), int(rec["mstyp"]), rec)
            if m_parts is None:
                raise err(rec, "the transducer's master side must be a part or a part set")
        members = []
        for crec, iface in zip(self.contacts, block.interfaces, strict=True):
            cs = self.side_parts(int(crec["ssid"]), int(crec["sstyp"]), crec)
            cm = self.side_parts(int(crec["msid"]), int(crec["mstyp"]), crec)
            if m_parts is not None:
                if cm is None:
                    raise err(rec, f"contact at {crec.file}:{crec.line} has a segment-set master side")
                inside = set(cm) & set(m_parts)
                if not inside:
                    continue
                if inside != set(cm):
                    raise err(
                        rec,
                        f"the contact at {crec.file}:{crec.line} has master parts {sorted(cm)} partly "
                        f"inside the transducer's master {sorted(m_parts)}; the kernel cannot split a "
                        "contact's force by master part",
                    )
            if cm is not None and set(cm) & set(s_parts) and not (cs and set(cs) & set(s_parts)):
                raise err(
                    rec,
                    f"the transducer's slave parts are on the master side of the contact at "
                    f"{crec.file}:{crec.line}; put them on its slave side (SSID)",
                )
            if cs is None:
                continue
            common = [p for p in cs if p in set(s_parts)]
            if common:
                members.append((iface.name, self.surface_of_parts(common, rec, iface.soft)))
        if not members:
            raise err(
                rec, "the transducer measures no contact (no contact has its slave parts on the slave side)"
            )
        name = f"T{cid}"
        self.c.report.transducer_ids.append(cid)
        self.c.report.transducer_names.append(name)
        return ForceGroup(name, tuple(members))

    def wall(self, rec: Record, number: int) -> RigidWall:
        require_default(rec, {"boxid": 0, "offset": 0.0, "birth": 0.0, "death": 1e20, "wvel": 0.0})
        rows = self.nset_rows(int(rec["nsid"]), rec)
        if int(rec.get("nsidex", 0)):
            rows = np.setdiff1d(rows, self.nset_rows(int(rec["nsidex"]), rec))
        tail = np.array([float(rec[a]) for a in ("xt", "yt", "zt")])
        head = np.array([float(rec[a]) for a in ("xh", "yh", "zh")])
        nrm = head - tail
        if not np.linalg.norm(nrm) > 0:
            raise err(rec, "the wall normal (XH-XT, YH-YT, ZH-ZT) is zero")
        fric = float(rec.get("fric", 0.0))
        if not 0.0 <= fric < 1.0:
            raise err(rec, f"FRIC={fric}: 0 <= FRIC < 1 (Coulomb) is supported")
        rwpnal = float(self.cc.get("rwpnal", 0.0)) if self.cc is not None else 0.0
        ksf = float(rec.get("rwksf", 1.0)) or 1.0
        nodes = rows[self.has_mass(rows)]
        if not nodes.size:
            raise err(rec, "the wall's node set holds no node with mass")
        # LS-DYNA *CONTROL_CONTACT RWPNAL: < 0 every node by penalty (scale |RWPNAL|); > 0 rigid-body
        # nodes by penalty, the others by the constraint method; = 0 (default) the constraint method,
        # which does not act on nodes of rigid bodies. The kernel's wall is a penalty wall on every node.
        rigid = int(np.count_nonzero(self.c.node_body[nodes] >= 0))
        if rwpnal < 0:
            sfs = -rwpnal * ksf
        elif rwpnal > 0:
            sfs = rwpnal * ksf
            if rigid < nodes.size:
                self.c.report.note(
                    f"*RIGIDWALL_PLANAR with RWPNAL={rwpnal:g} > 0: LS-DYNA holds the {nodes.size - rigid} "
                    "deformable nodes by its constraint method, the kernel by its penalty (f_s = RWPNAL * "
                    "RWKSF); RWPNAL < 0 means a penalty on every node in both"
                )
        elif rigid:
            raise err(
                rec,
                f"{rigid} of the wall's nodes belong to rigid bodies, which LS-DYNA's default constraint "
                "wall (*CONTROL_CONTACT RWPNAL = 0) does not hold, while the kernel's penalty wall would: "
                "give *CONTROL_CONTACT RWPNAL < 0 (every node by penalty, f_s = |RWPNAL| * RWKSF; "
                f"{-DEFAULT_SCALE:g} is the kernel's usual scale)",
            )
        else:
            sfs = DEFAULT_SCALE * ksf
            self.c.report.note(
                "*RIGIDWALL_PLANAR with RWPNAL=0 (LS-DYNA's constraint wall) runs as the kernel's "
                "penalty wall with f_s = 0.1 * RWKSF"
            )
        return RigidWall(
            f"RW{number}", tuple(tail.tolist()), tuple(nrm.tolist()), nodes, fs=fric, fd=fric, sfs=sfs
        )

    def has_mass(self, rows) -> np.ndarray:
        """Nodes the wall can act on: rigid-body nodes and nodes of elements or point masses."""
        used = np.zeros(len(self.c.x), bool)
        used[self.c.shell_rows.ravel()] = True
        used[self.c.solid_rows.ravel()] = True
        used[self.c.node_body >= 0] = True
        if self.model.point_mass is not None:
            used[self.model.point_mass > 0] = True
        return used[rows]

    # --------------------------------------------------------------- finish
    def finish(self, threads: int) -> None:
        m, rep = self.model, self.c.report
        if "t_end" not in self.control:
            raise DeckError(
                "*CONTROL_TERMINATION (ENDTIM) is required by pedcert solve",
                self.deck.files[0] if self.deck.files else None,
                None,
            )
        if self.dt_out is None:
            dt_out = min(0.1, self.control["t_end"])
            rep.note(f"no *DATABASE_* output keyword: sampling every {dt_out:g} ms, only solve.h5 is written")
        else:
            dt_out = self.dt_out[0]
        if "dt_abort_ratio" not in self.control:
            rep.note("DTMIN = 0: the kernel still stops as unstable below 1e-3 of the first step")
        m.control = Control(
            t_end=self.control["t_end"],
            dt_out=dt_out,
            tssfac=self.control.get("tssfac", 0.9),
            **({"dt_max": self.control["dt_max"]} if "dt_max" in self.control else {}),
            dt_mass_scale=self.control.get("dt_mass_scale", 0.0),
            gravity=tuple(self.gravity.tolist()),
            threads=int(threads),
            max_steps=self.control.get("max_steps"),
            bulk_q1=self.control.get("bulk_q1", 1.5),
            bulk_q2=self.control.get("bulk_q2", 0.06),
        )
        if np.any(self.v):
            m.velocity = self.v
        if self.fixed.any():
            m.fixed = self.fixed
        extra = ExtraNodeFields(
            self.fixed_rot if self.fixed_rot.any() else None, self.control.get("dt_abort_ratio")
        )
        if extra.fields(m):
            m.stages.append(extra)
        if self.contacts:
            block = ContactBlock()
            for k, rec in enumerate(self.contacts):
                cid = int(rec.get("cid", 0)) or (k + 1)
                block.interfaces.append(self.contact(rec, cid))
                rep.contact_ids.append(cid)
                rep.contact_names.append(f"C{cid}")
            if len(set(rep.contact_ids)) != len(rep.contact_ids):
                raise err(self.contacts[-1], f"contact ids {rep.contact_ids} repeat")
            m.stages.append(block)
            for k, rec in enumerate(self.transducers):
                block.groups.append(self.transducer(rec, len(self.contacts) + k + 1, block))
                if (
                    rep.transducer_ids[-1] in rep.contact_ids
                    or rep.transducer_ids.count(rep.transducer_ids[-1]) > 1
                ):
                    raise err(
                        rec, f"id {rep.transducer_ids[-1]} is already used by another contact or transducer"
                    )
        elif self.transducers:
            raise err(self.transducers[0], "a force transducer needs at least one contact to measure")
        if self.walls:
            block = RigidWallBlock()
            for k, rec in enumerate(self.walls):
                rw = int(rec.get("rwid", 0)) or (k + 1)
                block.walls.append(self.wall(rec, rw))
                rep.wall_names.append(f"RW{rw}")
            m.stages.append(block)


def contact_thickness(surface: Surface, rec: Record, field: str) -> Surface:
    """A contact side with SST (side A) / MST (side B) honoured.

    LS-DYNA: SST/MST > 0 is the contact thickness of that side's shell segments, overriding the shell
    thickness; the kernel's ``Surface.thickness`` is that contact thickness (offset t/2 on each side of
    the mid-surface). Solid faces have no contact thickness in the kernel, so a side with solid faces
    is refused; a negative value (LS-DYNA versions read it as a scale) is refused too.
    """
    t = float(rec.get(field, 0.0))
    if t == 0.0:
        return surface
    if t < 0.0:
        raise err(rec, f"{field.upper()}={t:g}: give the contact thickness (> 0) or 0 (the shell thickness)")
    if np.any(surface.thickness == 0.0):
        raise err(
            rec, f"{field.upper()}={t:g} on a side with solid faces: the kernel gives solids no thickness"
        )
    return Surface(surface.segments, t, surface.part, surface.k_penalty)


def apply_setup(c, model: FEModel, bodies: RigidBodies, *, threads: int = 1) -> None:
    """Honour ``c.deck.setup`` on ``model`` (compiler ``c`` from :mod:`pedcert.solve.compile`)."""
    s = _Setup(c, model, bodies)
    for rec in c.deck.setup:
        if base_keyword(rec) in c.ignore or rec.keyword.upper() in c.ignore:
            c.report.ignored.append((rec.keyword, rec.file, rec.line))
            continue
        s.apply(rec)
    s.finish(threads)
