"""Writes the committed seed corpus: well-formed FMI call sequences that the fuzzer
mutates from (instantiate, initialize, set inputs and step, get/set/serialize states,
deserialize mangled buffers, reset, terminate). Run from the repository root."""
import os, random, struct

TARGETS = ["friction_draft_gear", "draft_gear", "draft_gear_pair", "hydraulic_damper", "inclined_damper", "hydraulic_member", "spring_damper", "maxwell_element"]


def real(x):  # the driver's "realistic" class: a signed i32 times 1e-9
    return bytes([12]) + struct.pack("<i", int(round(x * 1e9)))


def session(rng, variant):
    b = bytearray()
    b += bytes([0, 0, variant, 2, 1, 0, 1, 1, 1])      # instantiate slot 0
    b += bytes([2, 0, 7, 7, 0, 7])                     # setup at t = 0
    b += bytes([3, 0, 4, 0])                           # enter, exit initialization
    q, v = 0.0, -0.3
    for k in range(rng.randint(5, 40)):
        v = rng.uniform(-0.6, 0.6) if rng.random() < 0.1 else v
        b += bytes([11, 0, 2, 1, 0, 1, 1]) + real(q) + real(v)   # set q, v (input 0 and 1)
        b += bytes([22, 0, 1, 3])                      # doStep(t, 1 ms)
        q += v * 1e-3
        if rng.random() < 0.2:
            b += bytes([8, 0, 3, 3, 2, 3, 3, 3, 4])     # getReal of a few
        if rng.random() < 0.1:
            b += bytes([16, 0, 1])                     # get a state
            b += bytes([19, 0, 2])                     # serialize it
            b += bytes([20, 0, rng.randrange(5)]) + bytes(rng.randrange(256) for _ in range(8))
            b += bytes([17, 0, 0])                     # set it back
    b += bytes([5, 0, 6, 0, 1, 0])                     # terminate, reset, free
    return bytes(b)


for t in TARGETS:
    d = os.path.join("fuzz", "corpus", t)
    os.makedirs(d, exist_ok=True)
    rng = random.Random(t)
    for i in range(4):
        with open(os.path.join(d, f"seed-{i}"), "wb") as f:
            f.write(session(rng, i))
