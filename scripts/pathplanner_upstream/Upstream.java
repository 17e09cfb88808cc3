// PathPlannerLib's Java path sampling and rotation blend (PathPlannerLib 2026.1, mjansen4857/
// pathplanner at its January 2026 head, MIT licence), copied from PathPlannerPath.createPath,
// samplePath, constraintsForWaypointPos, pointZoneForWaypointPos, precalcValues (the distance
// and the goal target), GeometryUtil.cubicLerp/calculateRadius and
// PathPlannerTrajectory.generateStates' rotation, with the WPILib types it needs written out
// below as wpimath 2026 has them (Translation2d, Rotation2d, MathUtil). The robot libraries
// themselves are not on this machine; this is the upstream arithmetic with its control flow
// unchanged, for `scripts/pathplanner_fixture.py` to run (java 17: `java Upstream.java IN`).
//
// Input (written by the fixture script): lines of numbers,
//   W n, then n lines "ax ay px py nx ny" (NaN for a null control point);
//   T m, then m lines "pos deg"; Z k, then k lines "min max v a wdeg alphadeg volts unl";
//   P j, then j lines "fx fy min max offsetdeg"; G "v a wdeg alphadeg volts unl";
//   S "startdeg goaldeg".
// Output: CSV x,y,rotation_rad,distance,waypoint_pos,max_velocity,max_acceleration,
// max_angular_velocity,max_angular_acceleration,nominal_voltage,unlimited.
import java.nio.file.*;
import java.util.*;

public class Upstream {
  static final double targetIncrement = 0.05;
  static final double targetSpacing = 0.2;

  static double clamp(double v, double lo, double hi) { return Math.max(lo, Math.min(v, hi)); }
  static double interpolate(double a, double b, double t) { return a + (b - a) * clamp(t, 0, 1); }

  record Translation2d(double x, double y) {
    Translation2d minus(Translation2d o) { return new Translation2d(x - o.x, y - o.y); }
    double getDistance(Translation2d o) { return Math.hypot(o.x - x, o.y - y); }
    Translation2d interpolate(Translation2d e, double t) {
      return new Translation2d(Upstream.interpolate(x, e.x, t), Upstream.interpolate(y, e.y, t));
    }
    Rotation2d getAngle() { return new Rotation2d(x, y); }
    double getX() { return x; }
    double getY() { return y; }
  }

  static final class Rotation2d {
    final double value, cos, sin;
    Rotation2d(double value) { this.value = value; cos = Math.cos(value); sin = Math.sin(value); }
    Rotation2d(double x, double y) {
      double m = Math.hypot(x, y);
      if (m > 1e-6) { cos = x / m; sin = y / m; } else { cos = 1.0; sin = 0.0; }
      value = Math.atan2(sin, cos);
    }
    static Rotation2d fromDegrees(double d) { return new Rotation2d(Math.toRadians(d)); }
    Rotation2d rotateBy(Rotation2d o) {
      return new Rotation2d(cos * o.cos - sin * o.sin, cos * o.sin + sin * o.cos);
    }
    Rotation2d plus(Rotation2d o) { return rotateBy(o); }
    Rotation2d unaryMinus() { return new Rotation2d(-value); }
    Rotation2d minus(Rotation2d o) { return rotateBy(o.unaryMinus()); }
    Rotation2d times(double s) { return new Rotation2d(value * s); }
    Rotation2d interpolate(Rotation2d end, double t) {
      return plus(end.minus(this).times(clamp(t, 0, 1)));
    }
    double getRadians() { return value; }
  }

  record PathConstraints(double v, double a, double w, double alpha, double volts, boolean unlimited) {
    static PathConstraints unlimitedConstraints(double volts) {
      double inf = Double.POSITIVE_INFINITY;
      return new PathConstraints(inf, inf, inf, inf, volts, true);
    }
  }
  record RotationTarget(double position, Rotation2d rotation) {}
  record ConstraintsZone(double minPosition, double maxPosition, PathConstraints constraints) {}
  record PointTowardsZone(Translation2d targetPosition, Rotation2d rotationOffset, double min, double max) {}
  record Waypoint(Translation2d prevControl, Translation2d anchor, Translation2d nextControl) {}

  static final class PathPoint {
    Translation2d position;
    RotationTarget rotationTarget;
    PathConstraints constraints;
    double distanceAlongPath = 0.0;
    double waypointRelativePos = 0.0;
    PathPoint(Translation2d p, RotationTarget r, PathConstraints c) { position = p; rotationTarget = r; constraints = c; }
  }

  static List<Waypoint> waypoints = new ArrayList<>();
  static List<RotationTarget> rotationTargets = new ArrayList<>();
  static List<ConstraintsZone> constraintZones = new ArrayList<>();
  static List<PointTowardsZone> pointTowardsZones = new ArrayList<>();
  static PathConstraints globalConstraints;

  static Translation2d cubicLerp(Translation2d a, Translation2d b, Translation2d c, Translation2d d, double t) {
    Translation2d p0 = a.interpolate(b, t).interpolate(b.interpolate(c, t), t);
    Translation2d p1 = b.interpolate(c, t).interpolate(c.interpolate(d, t), t);
    return p0.interpolate(p1, t);
  }

  static double calculateRadius(Translation2d a, Translation2d b, Translation2d c) {
    Translation2d vba = a.minus(b);
    Translation2d vbc = c.minus(b);
    double cross_z = (vba.getX() * vbc.getY()) - (vba.getY() * vbc.getX());
    int sign = (cross_z < 0) ? 1 : -1;
    double ab = a.getDistance(b);
    double bc = b.getDistance(c);
    double ac = a.getDistance(c);
    double p = (ab + bc + ac) / 2;
    double area = Math.sqrt(Math.abs(p * (p - ab) * (p - bc) * (p - ac)));
    return sign * (ab * bc * ac) / (4 * area);
  }

  static Translation2d samplePath(double waypointRelativePos) {
    double pos = clamp(waypointRelativePos, 0.0, waypoints.size() - 1.0);
    int i = (int) Math.floor(pos);
    if (i == waypoints.size() - 1) {
      i--;
    }
    double t = pos - i;
    return cubicLerp(waypoints.get(i).anchor(), waypoints.get(i).nextControl(),
        waypoints.get(i + 1).prevControl(), waypoints.get(i + 1).anchor(), t);
  }

  static PathConstraints constraintsForWaypointPos(double pos) {
    for (ConstraintsZone z : constraintZones) {
      if (pos >= z.minPosition() && pos <= z.maxPosition()) {
        return z.constraints();
      }
    }
    if (globalConstraints.unlimited()) {
      return PathConstraints.unlimitedConstraints(globalConstraints.volts());
    }
    return globalConstraints;
  }

  static PointTowardsZone pointZoneForWaypointPos(double pos) {
    for (PointTowardsZone z : pointTowardsZones) {
      if (pos >= z.min() && pos <= z.max()) {
        return z;
      }
    }
    return null;
  }

  // ---- PathPlannerPath.createPath, verbatim but for the point constructor's arguments ----
  static List<PathPoint> createPath() {
    List<RotationTarget> unaddedTargets = new ArrayList<>(rotationTargets);
    List<PathPoint> points = new ArrayList<>();
    int numSegments = waypoints.size() - 1;

    points.add(new PathPoint(samplePath(0.0), null, constraintsForWaypointPos(0.0)));
    points.get(0).waypointRelativePos = 0.0;

    double pos = targetIncrement;
    while (pos < numSegments) {
      Translation2d position = samplePath(pos);

      double distance = points.get(points.size() - 1).position.getDistance(position);
      if (distance <= 0.01) {
        pos = Math.min(pos + targetIncrement, numSegments);
        continue;
      }

      double prevWaypointPos = pos - targetIncrement;

      double delta = distance - targetSpacing;
      if (delta > targetSpacing * 0.25) {
        double correctIncrement = (targetSpacing * targetIncrement) / distance;
        pos = pos - targetIncrement + correctIncrement;
        position = samplePath(pos);
        if (points.get(points.size() - 1).position.getDistance(position) - targetSpacing
            > targetSpacing * 0.25) {
          pos = pos - (correctIncrement * 0.5);
          position = samplePath(pos);
        }
      } else if (delta < -targetSpacing * 0.25) {
        double correctIncrement = (targetSpacing * targetIncrement) / distance;
        pos = pos - targetIncrement + correctIncrement;
        position = samplePath(pos);
        if (points.get(points.size() - 1).position.getDistance(position) - targetSpacing
            < -targetSpacing * 0.25) {
          pos = pos + (correctIncrement * 0.5);
          position = samplePath(pos);
        }
      }

      RotationTarget target = null;
      PathPoint prevPoint = points.get(points.size() - 1);

      while (!unaddedTargets.isEmpty()
          && unaddedTargets.get(0).position() >= prevWaypointPos
          && unaddedTargets.get(0).position() <= pos) {
        if (Math.abs(unaddedTargets.get(0).position() - prevWaypointPos) < 0.001) {
          prevPoint.rotationTarget = unaddedTargets.remove(0);
        } else if (Math.abs(unaddedTargets.get(0).position() - pos) < 0.001) {
          target = unaddedTargets.remove(0);
        } else {
          RotationTarget t = unaddedTargets.remove(0);
          points.add(
              new PathPoint(samplePath(t.position()), t, constraintsForWaypointPos(t.position())));
          points.get(points.size() - 1).waypointRelativePos = t.position();
        }
      }

      points.add(new PathPoint(position, target, constraintsForWaypointPos(pos)));
      points.get(points.size() - 1).waypointRelativePos = pos;
      pos = Math.min(pos + targetIncrement, numSegments);
    }

    double trueIncrement = numSegments - (pos - targetIncrement);
    pos = numSegments;
    boolean invalid = true;
    while (invalid) {
      Translation2d position = samplePath(pos);

      double distance = points.get(points.size() - 1).position.getDistance(position);
      if (distance <= 0.01) {
        if (points.size() < 2) {
          points.add(new PathPoint(position, null, constraintsForWaypointPos(pos)));
          points.get(points.size() - 1).waypointRelativePos = pos;
        }
        break;
      }

      double prevPos = pos - trueIncrement;

      double delta = distance - targetSpacing;
      if (delta > targetSpacing * 0.25) {
        double correctIncrement = (targetSpacing * trueIncrement) / distance;
        pos = pos - trueIncrement + correctIncrement;
        trueIncrement = correctIncrement;

        position = samplePath(pos);

        if (points.get(points.size() - 1).position.getDistance(position) - targetSpacing
            > targetSpacing * 0.25) {
          pos = pos - (correctIncrement * 0.5);
          trueIncrement = correctIncrement * 0.5;
          position = samplePath(pos);
        }
      } else {
        invalid = false;
      }

      if (!unaddedTargets.isEmpty()) {
        if (Math.abs(unaddedTargets.get(0).position() - prevPos)
            <= Math.abs(unaddedTargets.get(0).position() - pos)) {
          points.get(points.size() - 1).rotationTarget = unaddedTargets.remove(0);
        }
      }

      points.add(new PathPoint(position, null, constraintsForWaypointPos(pos)));
      points.get(points.size() - 1).waypointRelativePos = pos;
      pos = numSegments;
    }

    for (int i = 1; i < points.size() - 1; i++) {
      var pointZone = pointZoneForWaypointPos(points.get(i).waypointRelativePos);
      if (pointZone != null) {
        Rotation2d angleToTarget =
            pointZone.targetPosition().minus(points.get(i).position).getAngle();
        Rotation2d rotation = angleToTarget.plus(pointZone.rotationOffset());
        points.get(i).rotationTarget =
            new RotationTarget(points.get(i).waypointRelativePos, rotation);
      }

      double curveRadius =
          calculateRadius(
              points.get(i - 1).position, points.get(i).position, points.get(i + 1).position);

      if (!Double.isFinite(curveRadius)) {
        continue;
      }

      if (Math.abs(curveRadius) < 0.25) {
        double before1WaypointPos =
            interpolate(points.get(i - 1).waypointRelativePos, points.get(i).waypointRelativePos, 0.33);
        double before2WaypointPos =
            interpolate(points.get(i - 1).waypointRelativePos, points.get(i).waypointRelativePos, 0.67);
        double after1WaypointPos =
            interpolate(points.get(i).waypointRelativePos, points.get(i + 1).waypointRelativePos, 0.33);
        double after2WaypointPos =
            interpolate(points.get(i).waypointRelativePos, points.get(i + 1).waypointRelativePos, 0.67);

        PathPoint before1 = new PathPoint(samplePath(before1WaypointPos), null, points.get(i).constraints);
        before1.waypointRelativePos = before1WaypointPos;
        PathPoint before2 = new PathPoint(samplePath(before2WaypointPos), null, points.get(i).constraints);
        before2.waypointRelativePos = before2WaypointPos;
        PathPoint after1 = new PathPoint(samplePath(after1WaypointPos), null, points.get(i).constraints);
        after1.waypointRelativePos = after1WaypointPos;
        PathPoint after2 = new PathPoint(samplePath(after2WaypointPos), null, points.get(i).constraints);
        after2.waypointRelativePos = after2WaypointPos;

        points.add(i, before2);
        points.add(i, before1);
        points.add(i + 3, after2);
        points.add(i + 3, after1);
        i += 4;
      } else if (Math.abs(curveRadius) < 0.5) {
        double beforeWaypointPos =
            interpolate(points.get(i - 1).waypointRelativePos, points.get(i).waypointRelativePos, 0.5);
        double afterWaypointPos =
            interpolate(points.get(i).waypointRelativePos, points.get(i + 1).waypointRelativePos, 0.5);

        PathPoint before = new PathPoint(samplePath(beforeWaypointPos), null, points.get(i).constraints);
        before.waypointRelativePos = beforeWaypointPos;
        PathPoint after = new PathPoint(samplePath(afterWaypointPos), null, points.get(i).constraints);
        after.waypointRelativePos = afterWaypointPos;

        points.add(i, before);
        points.add(i + 2, after);
        i += 2;
      }
    }

    return points;
  }

  // ---- PathPlannerTrajectory.generateStates: the rotation only ----
  static int getNextRotationTargetIdx(List<PathPoint> path, int startingIndex) {
    for (int i = startingIndex; i < path.size() - 1; i++) {
      if (path.get(i).rotationTarget != null) {
        return i;
      }
    }
    return path.size() - 1;
  }

  static Rotation2d cosineInterpolate(Rotation2d start, Rotation2d end, double t) {
    double t2 = (1.0 - Math.cos(t * Math.PI)) / 2.0;
    return start.interpolate(end, t2);
  }

  static List<Rotation2d> rotations(List<PathPoint> path, Rotation2d startingRotation) {
    List<Rotation2d> out = new ArrayList<>();
    int prevRotationTargetIdx = 0;
    Rotation2d prevRotationTargetRot = startingRotation;
    int nextRotationTargetIdx = getNextRotationTargetIdx(path, 0);
    Rotation2d nextRotationTargetRot = path.get(nextRotationTargetIdx).rotationTarget.rotation();
    for (int i = 0; i < path.size(); i++) {
      if (i > nextRotationTargetIdx) {
        prevRotationTargetIdx = nextRotationTargetIdx;
        prevRotationTargetRot = nextRotationTargetRot;
        nextRotationTargetIdx = getNextRotationTargetIdx(path, i);
        nextRotationTargetRot = path.get(nextRotationTargetIdx).rotationTarget.rotation();
      }
      double t =
          (path.get(i).distanceAlongPath - path.get(prevRotationTargetIdx).distanceAlongPath)
              / (path.get(nextRotationTargetIdx).distanceAlongPath
                  - path.get(prevRotationTargetIdx).distanceAlongPath);
      out.add(cosineInterpolate(prevRotationTargetRot, nextRotationTargetRot, t));
    }
    return out;
  }

  public static void main(String[] args) throws Exception {
    Scanner in = new Scanner(Files.readString(Path.of(args[0])));
    in.useLocale(Locale.ROOT);
    in.next("W");
    int n = in.nextInt();
    for (int k = 0; k < n; k++) {
      double ax = num(in), ay = num(in), px = num(in), py = num(in),
          nx = num(in), ny = num(in);
      waypoints.add(new Waypoint(Double.isNaN(px) ? null : new Translation2d(px, py),
          new Translation2d(ax, ay), Double.isNaN(nx) ? null : new Translation2d(nx, ny)));
    }
    in.next("T");
    int m = in.nextInt();
    for (int k = 0; k < m; k++) {
      rotationTargets.add(new RotationTarget(num(in), Rotation2d.fromDegrees(num(in))));
    }
    // PathPlannerPath sorts its targets by position.
    rotationTargets.sort(Comparator.comparingDouble(RotationTarget::position));
    in.next("Z");
    int z = in.nextInt();
    for (int k = 0; k < z; k++) {
      double lo = num(in), hi = num(in);
      constraintZones.add(new ConstraintsZone(lo, hi, constraints(in)));
    }
    in.next("P");
    int p = in.nextInt();
    for (int k = 0; k < p; k++) {
      double fx = num(in), fy = num(in), lo = num(in), hi = num(in);
      pointTowardsZones.add(new PointTowardsZone(new Translation2d(fx, fy),
          Rotation2d.fromDegrees(num(in)), lo, hi));
    }
    in.next("G");
    globalConstraints = constraints(in);
    in.next("S");
    Rotation2d start = Rotation2d.fromDegrees(num(in));
    Rotation2d goal = Rotation2d.fromDegrees(num(in));

    List<PathPoint> points = createPath();
    // precalcValues: the distance along the path and the goal's target.
    for (int i = 1; i < points.size(); i++) {
      points.get(i).distanceAlongPath = points.get(i - 1).distanceAlongPath
          + points.get(i - 1).position.getDistance(points.get(i).position);
    }
    points.get(points.size() - 1).rotationTarget = new RotationTarget(-1, goal);
    List<Rotation2d> rot = rotations(points, start);

    StringBuilder out = new StringBuilder();
    for (int i = 0; i < points.size(); i++) {
      PathPoint q = points.get(i);
      PathConstraints c = q.constraints;
      out.append(q.position.x()).append(',').append(q.position.y()).append(',')
          .append(rot.get(i).getRadians()).append(',').append(q.distanceAlongPath).append(',')
          .append(q.waypointRelativePos).append(',').append(c.v()).append(',').append(c.a())
          .append(',').append(c.w()).append(',').append(c.alpha()).append(',')
          .append(c.volts()).append(',').append(c.unlimited() ? 1 : 0).append('\n');
    }
    System.out.print(out);
  }

  /** A number as Python's repr writes it (Double.parseDouble reads it exactly; "nan" aside). */
  static double num(Scanner in) {
    String s = in.next();
    return s.equals("nan") ? Double.NaN : Double.parseDouble(s);
  }

  static PathConstraints constraints(Scanner in) {
    // PathConstraints.fromJson: the angular limits in degrees, held in radians.
    double v = num(in), a = num(in), w = Math.toRadians(num(in)),
        alpha = Math.toRadians(num(in)), volts = num(in);
    boolean unlimited = in.nextInt() == 1;
    return new PathConstraints(v, a, w, alpha, volts, unlimited);
  }
}
