"""The heel-pad edits (config/model_edits_heel_pads.yaml) as physics: a free impact on the
contact law of the feet (SmoothSphereHalfSpaceForce, Hunt-Crossley dissipation) loses a
fraction of its energy set by dissipation x touch-down speed alone, the bundled model's 2 s/m
more than heel pads lose, the edited 0.75 s/m what they lose."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from treadgait_ros.models import load_model
from treadgait_ros.models.edits import ModelEdits
from treadgait_ros.problems.block_motions import load_block_study
from treadgait_ros.problems.gait_settings import load_gait_settings

HEEL_PAD_LOSS = (0.30, 0.48)   # Bennett & Ker 1990 (cycling, in vitro), Ker 1996 (1 s rest: 0.33; pendulum: 0.48)


def impact_loss(model, speed: float) -> float:
    """1 - (rebound speed / touch-down speed)^2 of the block (its one sphere, level, no
    gravity: the contact alone) meeting the ground at `speed` [m/s]."""
    iy = model.coordinate_names.index("block_ty")
    radius = model.spec.spheres[0].radius
    start = radius + 2e-3   # 2 mm above the ground: the smoothed law's force is nil there

    def rate(_, y):
        q, qd = np.zeros(model.nq), np.zeros(model.nq)
        q[iy], qd[iy] = y
        force = float(np.asarray(model.contact_forces(q, qd, 0.0)[0])[1, 0])
        return [y[1], force / model.total_mass]

    def back(_, y):
        return y[0] - start
    back.terminal, back.direction = True, 1
    run = solve_ivp(rate, (0.0, 1.0), [start - 1e-9, -speed], events=back, rtol=1e-10, atol=1e-12,
                    max_step=1e-4)
    assert run.status == 1, "the block did not leave the ground"
    return 1.0 - (run.y_events[0][0][1] / speed) ** 2


@pytest.fixture(scope="module")
def dissipations(repo):
    """(bundled, edited) heel dissipation of the gait model [s/m], and the block model: the
    edited is the default model's (config/gait.yaml's model_edits end with the heel pads)."""
    settings = load_gait_settings()
    assert settings.model_edits[-1] == repo / "config" / "model_edits_heel_pads.yaml"
    bundled = settings.load_model(ModelEdits())
    edited = settings.load_model()
    heel = bundled.contact_names.index("contactHeel_r")
    block = load_model(load_block_study().model_file)
    assert block.spec.contacts[0].dissipation == bundled.spec.contacts[heel].dissipation == 2.0
    return bundled.spec.contacts[heel].dissipation, edited.spec.contacts[heel].dissipation, block


def with_dissipation(block, dissipation: float):
    return load_model(block.spec.source, ModelEdits(contact_dissipation_scale={
        block.contact_names[0]: dissipation / block.spec.contacts[0].dissipation}))


def test_the_loss_depends_on_dissipation_times_speed_alone(dissipations):
    """Hunt-Crossley: the restitution is a function of c v. Halving c and doubling v loses the
    same (within the smoothing of the law's ends); so does another mass."""
    _, _, block = dissipations
    half = with_dissipation(block, 1.0)
    assert impact_loss(half, 0.6) == pytest.approx(impact_loss(block, 0.3), abs=0.01)
    heavy = load_model(block.spec.source, ModelEdits(mass_scale=3.0))
    assert impact_loss(heavy, 0.3) == pytest.approx(impact_loss(block, 0.3), abs=0.01)
    losses = [impact_loss(block, v) for v in (0.1, 0.2, 0.4)]
    assert 0.0 < losses[0] < losses[1] < losses[2] < 1.0


def test_heel_pads_lose_what_heel_pads_lose(dissipations):
    """At 0.3 m/s, the heels' touch-down speed at 1.8 m/s in our gaits (0.28-0.33 m/s): the
    bundled 2 s/m loses more than the most heel pads lose; the edited dissipation within
    their range."""
    bundled, edited, block = dissipations
    assert edited == pytest.approx(0.375 * bundled)
    assert impact_loss(with_dissipation(block, bundled), 0.3) > HEEL_PAD_LOSS[1]
    # Ker 1996's 33 % after 1 s of rest, as in walking
    assert impact_loss(with_dissipation(block, edited), 0.3) == pytest.approx(0.335, abs=0.005)
    assert HEEL_PAD_LOSS[0] < impact_loss(with_dissipation(block, edited), 0.3) < HEEL_PAD_LOSS[1]
