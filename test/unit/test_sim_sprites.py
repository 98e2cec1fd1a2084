"""Sprite people: the library's checks, views, gait, recolouring and billboard rendering, on tiny made-up sprites."""
import hashlib
import json
import math
import os

import cv2
import numpy as np
import pytest

from person_follower.simulation import sprites
from person_follower.simulation.camera import STRIDE_PER_HEIGHT, CameraModel, PersonView, Renderer
from person_follower.simulation.raycast import GridRayCaster
from person_follower.simulation.scenario import load_scenario
from person_follower.simulation.sprites import (SHIRT, TROUSERS, SpriteFrame, SpriteLibrary, SpriteLibraryError,
                                                SpritePerson, garment_labels, recolour)
from person_follower.simulation.world import SimulationConfig, SimulationWorld

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# A 100-row sprite: head rows 0-14 (skin), torso 15-51 (grey, with a darker stripe), legs 52-99 (dark).
H, W = 100, 30


def make_frame(shade=0, stride_px=0, hair=(120, 150, 200)):
    bgr = np.zeros((H, W, 3), np.uint8)
    bgr[:15] = hair
    bgr[15:52] = (100, 100, 100)
    bgr[30:34] = (60, 60, 60)                       # a fold: 40 grey levels darker
    bgr[52:] = (40 + shade, 40, 40)
    alpha = np.zeros((H, W), np.float32)
    alpha[:, 5:25] = 1.0                            # an opaque 20 px wide body ...
    alpha[70:, 13:17] = 1.0 if stride_px == 0 else 0.0   # ... with a gap between the legs when striding
    return SpriteFrame(bgr, alpha, top=0, neck=15, hip=52, bottom=99, axis_u=14.5,
                       opaque_px=int((alpha >= 0.5).sum()))


def write_library(folder, people):
    """A library folder as tools/build_sprites.py writes it: PNGs, manifest with sha256s and checksum."""
    os.makedirs(folder, exist_ok=True)
    entries = []
    for person_id, views in people.items():
        entry = {'id': person_id, 'views': {}}
        for view, frames in views.items():
            metas = []
            for k, frame in enumerate(frames):
                name = '%s_%s_%02d.png' % (person_id, view, k)
                bgra = np.dstack([frame.bgr, (frame.alpha * 255).astype(np.uint8)])
                cv2.imwrite(os.path.join(folder, name), bgra)
                with open(os.path.join(folder, name), 'rb') as f:
                    digest = hashlib.sha256(f.read()).hexdigest()
                metas.append({'file': name, 'sha256': digest, 'top': frame.top, 'neck': frame.neck,
                              'hip': frame.hip, 'bottom': frame.bottom, 'axis_u': frame.axis_u})
            entry['views'][view] = {'frames': metas, 'standing': 0}
        entries.append(entry)
    manifest = {'format_version': sprites.FORMAT_VERSION, 'source': {}, 'people': entries}
    manifest['checksum'] = sprites.manifest_checksum(manifest)
    with open(os.path.join(folder, sprites.MANIFEST), 'w') as f:
        json.dump(manifest, f)


@pytest.fixture
def library_dir(tmp_path):
    folder = str(tmp_path / 'sprites')
    write_library(folder, {'a': {'back': [make_frame(0), make_frame(30, stride_px=4)],
                                 'left': [make_frame(60, hair=(30, 30, 30))]},
                           'b': {'front': [make_frame(90)]}})
    return folder


def test_a_complete_library_loads(library_dir):
    library = SpriteLibrary.load(library_dir)
    assert len(library) == 2
    a = library.people[0]
    assert a.views() == ['back', 'left'] and len(a.cycles['back']) == 2
    frame = a.cycles['back'][1]
    assert frame.bgr.shape == (H, W, 3) and frame.opaque_px == 20 * H - 4 * 30 and frame.body_height_px == 100
    assert int(frame.bgr[60, 10, 0]) == 70


@pytest.mark.parametrize('damage', ['no manifest', 'edited manifest', 'corrupt png', 'missing png',
                                    'older builder', 'newer builder'])
def test_a_missing_or_corrupt_library_is_refused_naming_make_setup(library_dir, damage):
    manifest = os.path.join(library_dir, sprites.MANIFEST)
    if damage == 'no manifest':
        os.remove(manifest)
    elif damage in ('older builder', 'newer builder'):
        # Intact and self-consistent, but built by another tools/build_sprites.py: make setup must
        # rebuild it, so it is refused as a corrupt one is (the builder's up-to-date check is this load).
        data = json.load(open(manifest))
        data['builder_version'] = sprites.BUILDER_VERSION + (-1 if damage == 'older builder' else 1)
        if data['builder_version'] == 1:
            del data['builder_version']                      # version 1 manifests carry no field
        data['checksum'] = sprites.manifest_checksum(data)
        json.dump(data, open(manifest, 'w'))
    elif damage == 'edited manifest':
        data = json.load(open(manifest))
        data['people'][0]['views']['back']['standing'] = 1          # checksum no longer matches
        json.dump(data, open(manifest, 'w'))
    elif damage == 'corrupt png':
        with open(os.path.join(library_dir, 'a_back_01.png'), 'r+b') as f:
            f.seek(60)
            f.write(b'\x00\x01\x02')
    else:
        os.remove(os.path.join(library_dir, 'b_front_00.png'))
    with pytest.raises(SpriteLibraryError) as error:
        SpriteLibrary.load(library_dir)
    assert 'make setup' in str(error.value)


def test_the_simulator_refuses_to_run_without_its_library(tmp_path):
    scenario = load_scenario(os.path.join(ROOT, 'scenarios', 'paper_two_corners.yaml'))
    with pytest.raises(SpriteLibraryError) as error:
        SimulationWorld(scenario, config=SimulationConfig(sprite_dir=str(tmp_path / 'nothing')))
    assert 'make setup' in str(error.value)
    SimulationWorld(scenario, config=SimulationConfig(person_model='blocks', sprite_dir=str(tmp_path / 'nothing')))


def person(views):
    return SpritePerson('p', {v: (make_frame(),) for v in views}, {v: 0 for v in views})


@pytest.mark.parametrize('views, heading, expected', [
    (('back', 'front', 'left', 'right'), 0.0, 'back'),          # walking away from the camera
    (('back', 'front', 'left', 'right'), math.pi, 'front'),     # towards it
    (('back', 'front', 'left', 'right'), 1.4, 'left'),          # across, to the camera's left
    (('back', 'front', 'left', 'right'), -1.4, 'right'),
    (('back', 'left'), -1.4, 'right'),                          # the left view mirrored
    (('back', 'left'), math.pi, 'back'),                        # no front: the back view, not a side
    (('front',), 0.0, 'front'),
    (('left',), math.pi, 'left'),
    (('back',), 1.4, 'back'),                                   # no side at all
])
def test_the_view_follows_the_walking_direction(views, heading, expected):
    assert person(views).view_for(heading) == expected


def test_a_mirrored_view_is_the_other_side_flipped():
    frame = make_frame()
    frame.bgr[20, 5] = (0, 0, 255)
    p = SpritePerson('p', {'left': (frame,)}, {'left': 0})
    frames, standing = p.cycle('right')
    assert tuple(frames[0].bgr[20, W - 1 - 5]) == (0, 0, 255)
    assert frames[0].axis_u == pytest.approx(W - 1 - 14.5)


def test_the_gait_phase_is_the_distance_walked():
    frames = tuple(make_frame() for _ in range(8))
    p = SpritePerson('p', {'back': frames}, {'back': 5})
    stride = STRIDE_PER_HEIGHT * 1.75
    assert p.frame_index('back', 0.0, True, stride) == 0
    assert p.frame_index('back', stride * 0.5, True, stride) == 4
    assert p.frame_index('back', stride * 1.99, True, stride) == 7
    assert p.frame_index('back', stride * 3.25, True, stride) == 2
    assert p.frame_index('back', stride * 0.5, False, stride) == 5          # standing


def test_garments_are_split_at_neck_and_hip():
    labels = garment_labels(make_frame())
    assert (labels[:15, 5:25] == 0).all()                                    # head kept
    assert (labels[15:52, 5:25] == SHIRT).all()
    shoes_from = 100 - 5
    assert (labels[52:shoes_from, 5:25] == TROUSERS).all() and (labels[shoes_from:] == 0).all()
    assert (labels[:, :5] == 0).all()                                        # transparent: kept


def lab_of(bgr):
    return cv2.cvtColor(np.asarray(bgr, np.float32).reshape(1, -1, 3) / 255.0, cv2.COLOR_BGR2LAB).reshape(-1, 3)


def test_recolouring_takes_the_scenario_colour_and_keeps_the_sprite_shading():
    frame = make_frame()
    shirt, trousers = (90, 110, 150), (130, 80, 60)                         # BGR: a brown shirt, blue-ish trousers
    out = recolour(frame, shirt, trousers)
    plain, fold = lab_of([out[20, 10], out[31, 10]])
    target = lab_of([shirt])[0]
    # The plain torso (the sprite's median) is the shirt colour; the fold keeps its lightness step.
    assert np.abs(plain - target).max() < 1.5
    source_plain, source_fold = lab_of([frame.bgr[20, 10], frame.bgr[31, 10]])
    assert fold[0] - plain[0] == pytest.approx(source_fold[0] - source_plain[0], abs=1.5)
    assert np.abs(lab_of([out[70, 10]])[0] - lab_of([trousers])[0]).max() < 1.5
    assert np.array_equal(out[5, 10], frame.bgr[5, 10])                      # the head is untouched
    hsv = cv2.cvtColor(out[20:21, 10:11], cv2.COLOR_BGR2HSV)[0, 0]
    assert abs(int(hsv[0]) - int(cv2.cvtColor(np.uint8([[shirt]]), cv2.COLOR_BGR2HSV)[0, 0, 0])) <= 1


def black_coat_frame():
    """make_frame's person in a coat clipped black in the video (L 0: no texture of its own)."""
    frame = make_frame()
    frame.bgr[15:52] = 0
    return frame


def test_a_garment_clipped_black_borrows_a_lighter_persons_texture(tmp_path):
    folder = str(tmp_path / 'sprites')
    # 'a' in a black coat seen from behind; 'b' in a grey shirt (L 42) with a fold, seen from the front.
    write_library(folder, {'a': {'back': [black_coat_frame()]}, 'b': {'front': [make_frame()]}})
    library = SpriteLibrary.load(folder)
    white, navy = (245, 245, 245), (90, 40, 20)
    texture = library.borrowed_texture(0, 'back', 0)
    assert set(texture) == {SHIRT}                  # the legs (L 16) have their own texture; b's lends none to b
    assert library.borrowed_texture(1, 'front', 0) == {}
    _, coat, _ = library.dressed(0, 'back', 0, white, navy)
    _, shirt, _ = library.dressed(1, 'front', 0, white, navy)
    plain, fold = lab_of([coat[20, 10], coat[31, 10]])
    own_plain, own_fold = lab_of([shirt[20, 10], shirt[31, 10]])
    # The black coat, recoloured white, shows b's fold (from the front view: no back view has one),
    # its lightness step as b's own white shirt shows it; before, it came out flat.
    assert own_fold[0] - own_plain[0] < -10
    assert fold[0] - plain[0] == pytest.approx(own_fold[0] - own_plain[0], abs=1.5)
    # At the renderer's texture contrast (1.6, a garment's own deviation amplified) the borrowed
    # deviation keeps its real amplitude (BORROWED_TEXTURE_GAIN 1): the fold as deep as b's in the video.
    _, strong, _ = library.dressed(0, 'back', 0, white, navy, texture_contrast=1.6)
    source_plain, source_fold = lab_of([make_frame().bgr[20, 10], make_frame().bgr[31, 10]])
    strong_plain, strong_fold = lab_of([strong[20, 10], strong[31, 10]])
    assert strong_fold[0] - strong_plain[0] == pytest.approx(source_fold[0] - source_plain[0], abs=1.5)
    flat = recolour(black_coat_frame(), white, navy)
    assert abs(lab_of([flat[31, 10]])[0][0] - lab_of([flat[20, 10]])[0][0]) < 1.0
    assert np.abs(lab_of([coat[20, 10]])[0] - lab_of([white])[0]).max() < 1.5    # the colour is the scenario's


def test_nobody_borrows_a_texture_from_themself(tmp_path):
    folder = str(tmp_path / 'sprites')
    write_library(folder, {'a': {'back': [black_coat_frame(), make_frame()]}})   # a's second frame is grey
    library = SpriteLibrary.load(folder)
    assert library.borrowed_texture(0, 'back', 0) == {}


def room(library):
    grid = np.zeros((400, 400), dtype=bool)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = True              # walls 10 m from the centre
    caster = GridRayCaster(grid, 0.05, (-10.0, -10.0), max_range_m=14.0)
    return Renderer(CameraModel(), caster, sprites=library)


def sprite_person(position, person_id='p', appearance=0, heading=0.0, walked=0.0, speed=0.0):
    return PersonView(person_id, position, 0.22, 1.75, (240, 240, 240), (60, 40, 30), (0, 0, 0), True,
                      heading_rad=heading, walked_m=walked, speed_mps=speed, appearance=appearance)


def test_a_billboard_stands_on_the_floor_at_its_height_and_distance(library_dir):
    library = SpriteLibrary.load(library_dir)
    camera = CameraModel()
    image, depth, boxes = room(library).render((0.0, 0.0), 0.0, [sprite_person((4.0, 0.0))])
    (box,) = boxes
    # 1.75 m at 4 m: from v = cy - fy * 0.28 / 4 to cy + fy * 1.47 / 4; 20 of the sprite's 100 rows wide.
    scale = 1.75 * camera.fy / 4.0 / 100.0
    assert box.v_min == pytest.approx(camera.cy - camera.fy * 0.28 / 4.0, abs=1.5)
    assert box.v_max == pytest.approx(camera.cy + camera.fy * 1.47 / 4.0, abs=1.5)
    assert box.u_max - box.u_min + 1 == pytest.approx(20 * scale, abs=2.0)
    assert (box.u_min + box.u_max) / 2.0 == pytest.approx(camera.cx + (19.5 / 2.0 - 14.5 + 5) * scale, abs=1.5)
    assert box.visible_fraction == pytest.approx(1.0, abs=0.03)
    # Depth where opaque: the front of a 0.22 m cylinder on the axis.
    centre_u = int(round(camera.cx + (15 - 14.5) * scale))
    assert depth[240, centre_u] == pytest.approx(4.0 - 0.22, abs=0.01)
    assert math.isnan(depth[240, 5]) or depth[240, 5] > 9.0                  # the wall beside


def test_the_billboard_is_hidden_by_a_wall_and_by_a_nearer_person(library_dir):
    library = SpriteLibrary.load(library_dir)
    grid = np.zeros((200, 200), dtype=bool)
    grid[90:110, 120:122] = True                                             # a wall 1 m ahead
    renderer = Renderer(CameraModel(), GridRayCaster(grid, 0.05, (-5.0, -5.0), max_range_m=14.0), sprites=library)
    _, _, boxes = renderer.render((0.0, 0.0), 0.0, [sprite_person((3.0, 0.0))])
    assert boxes == []
    near, far = sprite_person((2.0, 0.0), 'near'), sprite_person((4.0, 0.0), 'far', appearance=1)
    _, depth, boxes = room(library).render((0.0, 0.0), 0.0, [near, far])   # far listed last, drawn first
    by_id = {b.person_id: b for b in boxes}
    assert 'far' not in by_id or by_id['far'].visible_fraction < 0.1
    assert by_id['near'].visible_fraction > 0.6
    assert np.nanmin(depth[200:300, 300:340]) == pytest.approx(2.0 - 0.22, abs=0.02)


def test_the_gait_frame_and_the_view_change_the_picture(library_dir):
    library = SpriteLibrary.load(library_dir)
    renderer = room(library)
    stride = STRIDE_PER_HEIGHT * 1.75
    first, _, _ = renderer.render((0.0, 0.0), 0.0, [sprite_person((3.0, 0.0), walked=0.0, speed=0.6)])
    second, _, _ = renderer.render((0.0, 0.0), 0.0, [sprite_person((3.0, 0.0), walked=0.6 * stride, speed=0.6)])
    standing, _, _ = renderer.render((0.0, 0.0), 0.0, [sprite_person((3.0, 0.0), walked=0.6 * stride)])
    camera = CameraModel()
    scale = 1.75 * camera.fy / 3.0 / 100.0
    # Walking away (heading 0, view back): cycle frame 1 has a gap between the legs (sprite columns 13-16).
    between_legs = (int(camera.cy + camera.fy * 1.47 / 3.0 - 10 * scale), int(round(camera.cx + 0.5 * scale)))
    assert not np.array_equal(second[between_legs], first[between_legs])
    assert np.array_equal(standing, first)                                  # standing frame 0
    crossing, _, _ = renderer.render((0.0, 0.0), 0.0, [sprite_person((3.0, 0.0), heading=math.pi / 2)])
    assert not np.array_equal(crossing, first)                             # the left view


def test_the_built_library_has_eight_people_seen_from_front_and_back():
    library = SpriteLibrary.load(sprites.DEFAULT_DIR)
    assert library.selection_measured, (
        'no selection (sprites.NOT_DRAWN) for the library with manifest checksum %s: measure it with '
        'bench/bench_sim_detection.py --per-person' % library.checksum)
    assert len(library) >= 8                                        # the people scenarios show
    assert len(library.all_people) - len(library) == len(sprites.NOT_DRAWN[library.checksum])
    views = {v for p in library.people for v in p.views()}
    assert {'front', 'back'} <= views
    for p in library.people:
        for view in p.views():
            frames, standing = p.cycle(view)
            assert len(frames) >= 6 and 0 <= standing < len(frames)
