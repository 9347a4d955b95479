// Decodes messages that the C++ side encoded (files written by
// lcm_encode_samples) with the ropecage_types.jar that lcm-spy uses, and
// checks their fields. Exit code 0 when every check passes.
import java.io.DataInputStream;
import java.io.FileInputStream;
import java.io.IOException;

public class DecodeCppMessages {
  static int failures = 0;

  static void check(boolean ok, String what) {
    if (!ok) {
      System.out.println("FAIL: " + what);
      failures++;
    }
  }

  static DataInputStream open(String dir, String name) throws IOException {
    return new DataInputStream(new FileInputStream(dir + "/" + name));
  }

  public static void main(String[] args) throws Exception {
    String dir = args[0];
    ropecage.mesh_t m = new ropecage.mesh_t(open(dir, "mesh_t.bin"));
    check(m.header.seq == 42, "mesh seq");
    check(m.header.frame_name.equals("world"), "mesh frame");
    check(m.num_vertices == 4 && m.num_triangles == 4, "mesh sizes");
    check(m.vertices[3][2] == 1.0, "mesh vertex");
    check(m.triangles[2][1] == 3, "mesh triangle");
    check(m.validation_summary.equals("closed orientable 2-manifold"), "mesh summary");
    check(m.object_id == 2 && m.num_objects == 3, "mesh object id");
    ropecage.stage_status_t s = new ropecage.stage_status_t(open(dir, "stage_status_t.bin"));
    check(s.stage.equals("rc-rings") && !s.ok && s.input_seq == 42, "status fields");
    check(s.reason.equals("mesh_t: vertex 3 has a non-finite coordinate"), "status reason");
    check(s.object_id == 2 && s.num_objects == 3, "status object id");
    ropecage.grasp_set_t g = new ropecage.grasp_set_t(open(dir, "grasp_set_t.bin"));
    check(g.num_grasps == 1 && g.grasps[0].reason.equals("table collision"), "grasp set");
    check(g.grasps[0].quaternion[0] == 1.0, "grasp quaternion w");
    check(g.object_id == 2, "grasp set object id");
    try {
      new ropecage.mesh_t(open(dir, "corrupt.bin"));
      check(false, "a corrupted buffer must not decode");
    } catch (IOException e) {
      // expected: LCM reports the bad fingerprint
    }
    if (failures == 0) System.out.println("java decode: 4 C++-encoded messages checked, OK");
    System.exit(failures == 0 ? 0 : 1);
  }
}
