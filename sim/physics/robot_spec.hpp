// kenny's body: the proportions and limits of a TurtleBot3 Burger.
#pragma once

namespace plansim::sim {

struct RobotSpec {
    double wheel_radius = 0.033;  // m
    double track = 0.160;         // m between the wheels' contact points
    double wheel_mass = 0.05;     // kg each
    double chassis_mass = 0.9;    // kg: about 1 kg in all
    double chassis_length = 0.14, chassis_width = 0.14, chassis_height = 0.10;  // m
    double chassis_offset_x = -0.032;  // the chassis' centre lies behind the axle
    double caster_x = -0.081;          // m from the axle, a frictionless ball
    double caster_radius = 0.01;
    double footprint_radius = 0.105;  // m: the circle around the whole robot
    double max_speed = 0.22;          // m/s
    double max_turn_rate = 2.84;      // rad/s
    double max_acceleration = 1.0;    // m/s², rad/s² scaled by track/2 for turning
    double motor_torque = 0.5;        // N·m a hinge motor may apply
};

}  // namespace plansim::sim
