"""Scenes: built-ins load, overrides apply, and every kind of bad input is one clear line."""

import pytest

from sphshock.scene import SceneError, builtin_names, load_scene


def test_builtin_scenes_load():
    assert {"zisis2013", "bilayer", "homogeneous", "gap"} <= set(builtin_names())
    for name in builtin_names():
        scene = load_scene(name)
        assert scene.name == name


def test_zisis2013_is_the_sandwich_of_the_spec():
    scene = load_scene("zisis2013")
    layout = [(layer.material, tuple(layer.x), layer.u) for layer in scene.layers]
    assert layout == [
        ("gamma", (0.0, 0.5), 1.0),
        ("alpha", (0.5, 0.7), 0.0),
        ("beta", (0.7, 0.9), 0.0),
        ("alpha", (0.9, 1.1), 0.0),
    ]
    assert scene.materials["beta"].rho0 == 0.5 and scene.materials["beta"].Ca == 0.25
    # dt = 1e-4 is omega = 0.1 of the limit (20) at n_l = 400
    assert scene.time_step() == pytest.approx(0.1 * scene.cfl_limit())


def test_overrides_reach_nested_fields_and_lists():
    scene = load_scene(
        "zisis2013",
        [
            "n_per_length=1600",
            "numerics.alpha_rho=0.1",
            "layers.1.x=[0.5, 0.75]",
            "layers.2.x=[0.75, 0.9]",
            "effects.viscosity=off",
        ],
    )
    assert scene.n_per_length == 1600
    assert scene.numerics.alpha_rho == 0.1
    assert scene.layers[1].x == (0.5, 0.75)
    assert scene.effects.viscosity == "off"


def test_yaml_booleans_read_as_switches(tmp_path):
    text = (
        load_scene("homogeneous")
        .to_yaml()
        .replace("variable_h: 'on'", "variable_h: off")
        .replace("mass_flux: 'on'", "mass_flux: on")
    )
    path = tmp_path / "scene.yaml"
    path.write_text(text)
    scene = load_scene(path)
    assert scene.effects.variable_h == "off" and scene.effects.mass_flux == "on"


def test_cfl_factor_instead_of_dt():
    scene = load_scene("zisis2013", ["numerics.dt=null", "numerics.cfl=0.2", "n_per_length=800"])
    assert scene.time_step() == pytest.approx(0.2 * 1.2 / 800 / (2.0 + 1.0))


@pytest.mark.parametrize(
    "overrides, field",
    [
        (["layers.2.x=[0.65, 0.9]"], "layers.2.x"),  # overlapping layers
        (["layers.1.x=[0.6, 0.6]"], "layers.1.x"),  # empty layer
        (["layers.1.x=[0.5, 0.501]"], "layers.1.x"),  # thinner than one spacing
        (["materials.beta.rho0=0"], "materials.beta.rho0"),
        (["materials.alpha.Ca=-1"], "materials.alpha.Ca"),
        (["n_per_length=0"], "n_per_length"),
        (["output_times=[0.1, 0.5]"], "output_times.1"),  # beyond t_end
        (["output_times=[-0.1]"], "output_times.0"),
        (["colour=red"], "colour"),  # unknown key
        (["numerics.alfa_rho=0.1"], "numerics.alfa_rho"),
        (["effects.gravity=on"], "effects.gravity"),  # unknown effect
        (["effects.viscosity=maybe"], "effects.viscosity"),
        (["numerics.dt=0.01"], "numerics.dt"),  # above the CFL limit (20)
        (["numerics.cfl=0.1"], "numerics"),  # dt and cfl both given
        (["layers.1.material=delta"], "layers.1.material"),
    ],
)
def test_bad_input_is_one_line_naming_the_field(overrides, field):
    with pytest.raises(SceneError) as err:
        load_scene("zisis2013", overrides)
    message = str(err.value)
    assert "\n" not in message
    assert f"{field}:" in message


def test_unknown_scene_lists_the_builtins():
    with pytest.raises(SceneError, match="zisis2013"):
        load_scene("no-such-scene")


def test_malformed_override():
    with pytest.raises(SceneError, match="key=value"):
        load_scene("zisis2013", ["n_per_length"])


def test_off_lattice_edge_is_rounded_with_a_warning():
    with pytest.warns(UserWarning, match="layers.1.x"):
        scene = load_scene("zisis2013", ["layers.1.x=[0.5, 0.7013]", "layers.2.x=[0.7013, 0.9]"])
    assert scene.layer_index_ranges()[1] == (200, 281)
