// The plan run of a JSHOP2 problem compiled by `java JSHOP2.InternalDomain -r PROBLEM`, printed
// as JSHOP2 1.0.3 prints its plans (and `chop plan` does): a blank line, "N plan(s) were
// found:", then per plan a blank line, "Plan #I:" and the plan, then two blank lines.
// usage: java -cp CLASSES:. PrintPlans PROBLEM_CLASS
import java.util.LinkedList;

public class PrintPlans {
  public static void main(String[] args) throws Exception {
    Object plans = Class.forName(args[0]).getMethod("getPlans").invoke(null);
    LinkedList<?> list = (LinkedList<?>) plans;
    StringBuilder out = new StringBuilder();
    out.append('\n').append(list.size()).append(" plan(s) were found:\n");
    int i = 0;
    for (Object plan : list) out.append("\nPlan #").append(++i).append(":\n").append(plan);
    out.append("\n\n");
    System.out.print(out);
    System.out.flush();
  }
}
