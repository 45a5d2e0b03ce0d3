// The C++ -> Java half of lcmtypes_interop_test: decodes every sample that
// lcmtypes_sample_writer encoded in C++ with the classes of wbcd_lcmtypes.jar (the ones lcm-spy
// loads), re-encodes it in Java and requires the same bytes, plus a few field values.
// Run as a single-file program: java -cp lcm.jar:wbcd_lcmtypes.jar LcmInterop.java DIR

import java.io.ByteArrayOutputStream;
import java.io.DataOutputStream;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.Arrays;

public class LcmInterop {
  static int failures = 0;

  static void check(boolean ok, String what) {
    if (!ok) {
      System.out.println("FAILED: " + what);
      failures++;
    }
  }

  static byte[] reencode(lcm.lcm.LCMEncodable m) throws Exception {
    ByteArrayOutputStream bytes = new ByteArrayOutputStream();
    m.encode(new DataOutputStream(bytes));
    return bytes.toByteArray();
  }

  static byte[] read(Path dir, String type) throws Exception {
    return Files.readAllBytes(dir.resolve(type + ".bin"));
  }

  public static void main(String[] args) throws Exception {
    Path dir = Path.of(args[0]);
    int decoded = 0;

    byte[] b = read(dir, "robot_state_t");
    wbcd.robot_state_t state = new wbcd.robot_state_t(b);
    check(Arrays.equals(reencode(state), b), "robot_state_t bytes");
    check(state.tick == 123456789L, "robot_state_t.tick");
    check(state.mode == wbcd.wbc_status_t.MODE_ACTIVE, "robot_state_t.mode");
    check(state.q.length == wbcd.robot_state_t.NUM_JOINTS, "robot_state_t.q length");
    decoded++;

    b = read(dir, "reference_t");
    wbcd.reference_t ref = new wbcd.reference_t(b);
    check(Arrays.equals(reencode(ref), b), "reference_t bytes");
    check(ref.seq == 7 && ref.validity_us == 50000, "reference_t.seq, validity_us");
    check(ref.wheel_mode[1] == wbcd.reference_t.WHEEL_DRIVE, "reference_t.wheel_mode");
    check(ref.hand_force_mode == wbcd.reference_t.HAND_FORCE_LIMIT && ref.hand_force_n == 12.5,
        "reference_t.hand_force_mode, hand_force_n");
    decoded++;

    b = read(dir, "command_t");
    wbcd.command_t cmd = new wbcd.command_t(b);
    check(Arrays.equals(reencode(cmd), b), "command_t bytes");
    check(cmd.request == wbcd.command_t.REQUEST_ESTOP, "command_t.request");
    check("operator".equals(cmd.source), "command_t.source");
    decoded++;

    b = read(dir, "wbc_status_t");
    wbcd.wbc_status_t status = new wbcd.wbc_status_t(b);
    check(Arrays.equals(reencode(status), b), "wbc_status_t bytes");
    check(status.num_tasks == 3 && "end_effector".equals(status.task_name[2]),
        "wbc_status_t.task_name");
    check(status.reason == wbcd.wbc_status_t.REASON_STALE_REFERENCE, "wbc_status_t.reason");
    check(status.hand_force_ticks == 600, "wbc_status_t.hand_force_ticks");
    decoded++;

    b = read(dir, "hal_status_t");
    wbcd.hal_status_t hal = new wbcd.hal_status_t(b);
    check(Arrays.equals(reencode(hal), b), "hal_status_t bytes");
    check(hal.num_devices == 2 && "lf_hfe".equals(hal.device_name[1]), "hal_status_t.device_name");
    check(hal.bus_load[0] == 0.42, "hal_status_t.bus_load");
    decoded++;

    // A message of one type is refused by another type's decoder (the fingerprint).
    boolean refused = false;
    try {
      new wbcd.reference_t(read(dir, "robot_state_t"));
    } catch (java.io.IOException e) {
      refused = true;
    }
    check(refused, "robot_state_t bytes refused by reference_t");

    System.out.println("wbcd types decoded by Java: " + decoded + ", failures: " + failures);
    System.exit(failures == 0 ? 0 : 1);
  }
}
