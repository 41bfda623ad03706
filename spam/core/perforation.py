"""When a ball has gone through a plate: the one perforation rule of every method [book 9.10-9.13]."""


def perforated(ball_y: float, radius: float, direction: float, far_surface: float, body_shift: float) -> bool:
    """The ball has gone through: wholly beyond the plate's far surface (its original position `far_surface`,
    carried along by the body's centre-of-mass displacement `body_shift`) in its direction of flight `direction`
    (+-1). One definition for every method [book 9.10-9.13]."""
    return bool(direction * (ball_y - body_shift) - radius > direction * far_surface)
