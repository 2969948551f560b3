openapi: 3.0.3
info:
  title: chop serve
  version: 0.1.0
  description: >
    The executive of chop, live: people (or programs) send requests, the robot's skills
    claim actions and report them done or failed, sensors report world changes, and a
    page follows the robot. Every route but GET /health needs `Authorization: Bearer
    TOKEN` (or the page's cookie). Each token is one credential with a role (robot,
    caregiver, viewer, admin); `x-roles` on each operation lists the roles that may call
    it, and any other role gets 403 with the `Forbidden` body naming them; an unknown
    token, or none, gets 401. Times are seconds on the server's clock, which goes on
    from the journal's last time across restarts. Calls that change state may carry an
    `Idempotency-Key` header: a retried call with the same key is answered 200 with
    `Idempotent-Replayed: true` and not applied again. See docs/serve.md.
servers:
  - url: http://127.0.0.1:8080
  - url: https://127.0.0.1:8080
    description: with --tls-cert and --tls-key
security:
  - bearer: []
paths:
  /health:
    get:
      summary: The server is up (no token needed; says nothing else)
      security: []
      responses:
        "200": {description: up, content: {application/json: {schema: {$ref: "#/components/schemas/Health"}}}}
  /requests:
    post:
      summary: A request arrives
      x-roles: [caregiver, admin]
      parameters: [{$ref: "#/components/parameters/IdempotencyKey"}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/NewRequest"}
      responses:
        "201": {description: accepted, content: {application/json: {schema: {$ref: "#/components/schemas/Submitted"}}}}
        "200": {description: a retry of an accepted call (same Idempotency-Key), content: {application/json: {schema: {$ref: "#/components/schemas/Submitted"}}}}
        "400": {$ref: "#/components/responses/Error"}
        "401": {$ref: "#/components/responses/Error"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "413": {$ref: "#/components/responses/Error"}
        "415": {$ref: "#/components/responses/Error"}
        "422": {$ref: "#/components/responses/Error"}
    get:
      summary: >
        The working set, in arrival order: every unfinished request and the most recently
        finished ones (chop serve --keep-finished, default 1,000); older finished requests
        are retired (counted in `retired`, and in GET /schedule's totals)
      x-roles: [caregiver, viewer, admin]
      responses:
        "200": {description: the requests, content: {application/json: {schema: {$ref: "#/components/schemas/RequestList"}}}}
        "401": {$ref: "#/components/responses/Error"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /requests/{id}:
    parameters: [{name: id, in: path, required: true, schema: {type: integer, minimum: 0}}]
    get:
      summary: One request
      x-roles: [caregiver, viewer, admin]
      responses:
        "200": {description: the request, content: {application/json: {schema: {$ref: "#/components/schemas/Request"}}}}
        "401": {$ref: "#/components/responses/Error"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {description: no request was ever given this id, content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
        "410": {$ref: "#/components/responses/Retired"}
    delete:
      summary: Cancel a request that has not finished
      x-roles: [caregiver, admin]
      parameters: [{$ref: "#/components/parameters/IdempotencyKey"}]
      responses:
        "200": {description: cancelled, content: {application/json: {schema: {$ref: "#/components/schemas/Submitted"}}}}
        "401": {$ref: "#/components/responses/Error"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/Error"}
        "409": {$ref: "#/components/responses/Error"}
        "410": {$ref: "#/components/responses/Retired"}
  /actions/next:
    post:
      summary: The action the robot must run now (the same one again while it runs)
      x-roles: [robot, admin]
      responses:
        "200": {description: the action, leased until lease_end, content: {application/json: {schema: {$ref: "#/components/schemas/Action"}}}}
        "204": {description: nothing to do}
        "401": {$ref: "#/components/responses/Error"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /actions/{id}/done:
    parameters:
      - {name: id, in: path, required: true, schema: {type: integer, minimum: 1}}
      - {$ref: "#/components/parameters/IdempotencyKey"}
    post:
      summary: The action finished as planned
      x-roles: [robot, admin]
      responses:
        "200": {description: recorded, content: {application/json: {schema: {$ref: "#/components/schemas/Reported"}}}}
        "401": {$ref: "#/components/responses/Error"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/Error"}
        "409": {$ref: "#/components/responses/Error"}
  /actions/{id}/failed:
    parameters:
      - {name: id, in: path, required: true, schema: {type: integer, minimum: 1}}
      - {$ref: "#/components/parameters/IdempotencyKey"}
    post:
      summary: The action failed; its effects do not hold, the changes do
      x-roles: [robot, admin]
      requestBody:
        required: false
        content:
          application/json:
            schema: {$ref: "#/components/schemas/Failure"}
      responses:
        "200": {description: recorded; the executive replans, content: {application/json: {schema: {$ref: "#/components/schemas/Reported"}}}}
        "400": {$ref: "#/components/responses/Error"}
        "401": {$ref: "#/components/responses/Error"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/Error"}
        "409": {$ref: "#/components/responses/Error"}
        "415": {$ref: "#/components/responses/Error"}
        "422": {$ref: "#/components/responses/Error"}
  /world:
    post:
      summary: The sensors saw the world change
      x-roles: [robot, caregiver, admin]
      parameters: [{$ref: "#/components/parameters/IdempotencyKey"}]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/WorldChange"}
      responses:
        "200": {description: accepted, content: {application/json: {schema: {$ref: "#/components/schemas/Accepted"}}}}
        "400": {$ref: "#/components/responses/Error"}
        "401": {$ref: "#/components/responses/Error"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "415": {$ref: "#/components/responses/Error"}
        "422": {$ref: "#/components/responses/Error"}
  /plan:
    get:
      summary: >
        The current plan: its remaining steps in order (the running action first), and its
        decomposition, part by part, each a plan as `chop plan --format json` writes it
      x-roles: [caregiver, viewer, admin]
      responses:
        "200": {description: the plan, content: {application/json: {schema: {$ref: "#/components/schemas/Plan"}}}}
        "401": {$ref: "#/components/responses/Error"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /schedule:
    get:
      summary: >
        The working set's requests with their times (unfinished ones forecast from the plan),
        and totals over every request since the journal began, retired ones included
      x-roles: [caregiver, viewer, admin]
      responses:
        "200": {description: the schedule, content: {application/json: {schema: {$ref: "#/components/schemas/Schedule"}}}}
        "401": {$ref: "#/components/responses/Error"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /task-kinds:
    get:
      summary: The tasks a request may name, with their categories
      x-roles: [caregiver, viewer, admin]
      responses:
        "200": {description: the kinds, content: {application/json: {schema: {$ref: "#/components/schemas/TaskKinds"}}}}
        "401": {$ref: "#/components/responses/Error"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /events:
    get:
      summary: Server-sent events, one per line of the executive's log (data is an Event)
      x-roles: [caregiver, viewer, admin]
      parameters:
        - {name: token, in: query, required: false, schema: {type: string}, description: for EventSource, which cannot send headers}
        - {name: after, in: query, required: false, schema: {type: integer}, description: resume after this seq (or Last-Event-ID)}
      responses:
        "200": {description: the stream, content: {text/event-stream: {schema: {type: string}}}}
        "401": {$ref: "#/components/responses/Error"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "503": {description: "every stream place is taken (the worker threads less those kept for calls; see --threads); Retry-After says when to try again", content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
  /:
    get:
      summary: >
        The live page (HTML); ?token=... sets an HttpOnly SameSite=Strict cookie (Secure over
        HTTPS) and redirects to /. The page shows who is signed in and hides what the role
        may not do (GET /me).
      security: []
      x-roles: [caregiver, viewer, admin]
      responses:
        "200": {description: the page, content: {text/html: {schema: {type: string}}}}
        "303": {description: signed in; the cookie is set}
        "401": {description: the page asking for the token (none, or an unknown one), content: {text/html: {schema: {type: string}}}}
        "403": {description: "the sign-in page, saying the credential's role (a robot's) may not read the page", content: {text/html: {schema: {type: string}}}}
  /login:
    post:
      summary: The sign-in form's target (body `token=TOKEN`, form-encoded); as GET /?token=
      security: []
      x-roles: [caregiver, viewer, admin]
      requestBody:
        content:
          application/x-www-form-urlencoded:
            schema: {type: object, properties: {token: {type: string}}}
      responses:
        "303": {description: signed in; the cookie is set and the reply sends the browser to /}
        "401": {description: the sign-in page again (no token, or an unknown one), content: {text/html: {schema: {type: string}}}}
        "403": {description: "the sign-in page, saying the credential's role (a robot's) may not read the page", content: {text/html: {schema: {type: string}}}}
  /logout:
    post:
      summary: Signs out (the page's cookie is cleared) and sends the browser to /
      security: []
      responses:
        "303": {description: signed out}
  /me:
    get:
      summary: Who the token is (role and name) and what it may do; the page hides the rest
      x-roles: [robot, caregiver, viewer, admin]
      responses:
        "200": {description: the caller, content: {application/json: {schema: {$ref: "#/components/schemas/Me"}}}}
        "401": {$ref: "#/components/responses/Error"}
  /axis:
    get:
      summary: >
        The labels of a time axis from 0 to `end` seconds, at round steps (1, 2 or 5 times a
        power of ten, at most 10 intervals): the rule of `chop run --format html`'s axis, for
        the live page
      x-roles: [caregiver, viewer, admin]
      parameters:
        - {name: end, in: query, required: true, schema: {type: number, minimum: 0, maximum: 1.0e+12}}
      responses:
        "200": {description: the labels, content: {application/json: {schema: {$ref: "#/components/schemas/Axis"}}}}
        "400": {$ref: "#/components/responses/Error"}
        "401": {$ref: "#/components/responses/Error"}
        "403": {$ref: "#/components/responses/Forbidden"}
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: >
        A token of the tokens file (`--tokens FILE`, lines `ROLE NAME sha256:HEX`) or of
        `--token-file` (an admin). The page sends the same token as the cookie `chop_token`.
        Roles: robot (POST /actions/next, /actions/{id}/done|failed for its robot, POST
        /world), caregiver (submit, cancel, POST /world, every GET), viewer (every GET),
        admin (everything). With one robot, a robot credential controls that robot whatever
        its name.
  parameters:
    IdempotencyKey: {name: Idempotency-Key, in: header, required: false, schema: {type: string}}
  responses:
    Error:
      description: refused; nothing changed
      content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}
    Forbidden:
      description: the credential is known, but its role may not make this call; `needs` lists the roles that may (x-roles)
      content: {application/json: {schema: {$ref: "#/components/schemas/Forbidden"}}}
    Retired:
      description: >
        the request finished and left the working set (more than --keep-finished requests
        finished after it); its record lives on in the journal (`chop run --journal`)
      content: {application/json: {schema: {$ref: "#/components/schemas/Retired"}}}
  schemas:
    Error:
      type: object
      required: [error]
      additionalProperties: false
      properties:
        error: {$ref: "#/components/schemas/ErrorDetail"}
    ErrorDetail:
      type: object
      required: [message, file, line, column, rendered]
      additionalProperties: false
      properties:
        message: {type: string}
        file: {type: string, description: "'request' (the task text), 'request body' (the JSON), 'world.add[0]', ..."}
        line: {type: integer, minimum: 0}
        column: {type: integer, minimum: 0}
        rendered: {type: string, description: "compiler-style: file:line:col: error: message, the line, a caret"}
    Role: {type: string, enum: [robot, caregiver, viewer, admin]}
    Forbidden:
      type: object
      required: [error, role, name, needs]
      additionalProperties: false
      properties:
        error: {$ref: "#/components/schemas/ErrorDetail"}
        role: {$ref: "#/components/schemas/Role"}
        name: {type: string, description: the credential's name}
        needs: {type: array, items: {$ref: "#/components/schemas/Role"}, description: the roles that may make this call}
    Me:
      type: object
      required: [role, name, may]
      additionalProperties: false
      properties:
        role: {$ref: "#/components/schemas/Role"}
        name: {type: string}
        may:
          type: array
          items: {type: string, enum: [read, submit, cancel, world, actions]}
          description: "read: every GET; submit: POST /requests; cancel: DELETE /requests/{id}; world: POST /world; actions: the /actions routes"
    Axis:
      type: object
      required: [end, ticks]
      additionalProperties: false
      properties:
        end: {type: number}
        ticks: {type: array, items: {type: number}, description: "0, step, 2 step, ... up to end"}
    Retired:
      type: object
      required: [id, status, error]
      additionalProperties: false
      properties:
        id: {type: integer, minimum: 0}
        status: {type: string, enum: [retired]}
        error: {$ref: "#/components/schemas/ErrorDetail"}
    Health:
      type: object
      required: [status]
      additionalProperties: false
      properties: {status: {type: string, enum: [ok]}}
    NewRequest:
      type: object
      required: [task]
      additionalProperties: false
      properties:
        task: {type: string, example: "(emergency_fall grandma)"}
        within:
          type: number
          minimum: 0
          description: >-
            optional: the request should be done within this many seconds of its arrival. The
            deadline (arrival + within) is journaled; under --order optimal the robot orders each
            category by least lateness first; the schedule says met or missed.
    Submitted:
      type: object
      required: [id, status]
      additionalProperties: false
      properties:
        id: {type: integer, minimum: 0}
        status: {$ref: "#/components/schemas/Status"}
    Status: {type: string, enum: [waiting, running, done, impossible, cancelled]}
    Time: {type: number, nullable: true}
    Request:
      type: object
      required: [id, task, category, rank, table_time, status, arrival, start, finish, reason, actions, failures, preemptions]
      additionalProperties: false
      properties:
        id: {type: integer, minimum: 0}
        task: {type: string}
        category: {type: string}
        rank: {type: integer}
        table_time: {type: number}
        status: {$ref: "#/components/schemas/Status"}
        arrival: {type: number}
        start: {$ref: "#/components/schemas/Time"}
        finish: {$ref: "#/components/schemas/Time"}
        reason: {type: string}
        actions: {type: integer, minimum: 0}
        failures: {type: integer, minimum: 0}
        preemptions: {type: integer, minimum: 0}
        deadline: {$ref: "#/components/schemas/Time", description: "when it should be done by (arrival + within); null: no deadline"}
    RequestList:
      type: object
      required: [requests, retired]
      additionalProperties: false
      properties:
        requests: {type: array, items: {$ref: "#/components/schemas/Request"}}
        retired: {type: integer, minimum: 0, description: finished requests no longer listed}
    Action:
      type: object
      required: [id, action, name, args, request, cost, duration, start, lease_end]
      additionalProperties: false
      properties:
        id: {type: integer, minimum: 1}
        action: {type: string, example: "(!move dock bedroom)"}
        name: {type: string, example: "!move"}
        args: {type: array, items: {type: string}}
        request: {type: integer, minimum: 0}
        cost: {type: number}
        duration: {type: number}
        start: {type: number}
        lease_end: {type: number, description: unreported by then, the server fails it and replans}
    Reported:
      type: object
      required: [action, status]
      additionalProperties: false
      properties:
        action: {type: integer, minimum: 1}
        status: {type: string, enum: [done, failed]}
    Atoms: {type: array, items: {type: string, example: "(blocked kitchen)"}}
    Failure:
      type: object
      additionalProperties: false
      properties:
        add: {$ref: "#/components/schemas/Atoms"}
        delete: {$ref: "#/components/schemas/Atoms"}
        why: {type: string}
    WorldChange:
      type: object
      additionalProperties: false
      properties:
        add: {$ref: "#/components/schemas/Atoms"}
        delete: {$ref: "#/components/schemas/Atoms"}
    Accepted:
      type: object
      required: [status]
      additionalProperties: false
      properties: {status: {type: string, enum: [accepted]}}
    Plan:
      type: object
      required: [running, steps, plans]
      additionalProperties: false
      properties:
        running:
          nullable: true
          allOf: [{$ref: "#/components/schemas/Action"}]
        steps:
          type: array
          items:
            type: object
            required: [action, request, cost, duration, running]
            additionalProperties: false
            properties:
              action: {type: string}
              request: {type: integer}
              cost: {type: number}
              duration: {type: number}
              running: {type: boolean}
        plans:
          description: >
            The decomposition of the current plan, one part per planner call that made it,
            in the order the robot runs them: with the priority and arrival policies one part
            per request, with jshop2 one for every request together. The primitive leaves
            whose step is past `executed`, in step order and part after part, are `steps`.
          type: array
          items:
            type: object
            required: [requests, roots, executed, plan]
            additionalProperties: false
            properties:
              requests: {type: array, items: {type: integer, minimum: 0}, description: the requests this part serves}
              roots: {type: array, items: {type: array, items: {type: integer, minimum: 0}}, description: "for each of requests, its root nodes in plan.tree"}
              executed: {type: integer, minimum: 0, description: steps of this part already done}
              plan: {$ref: "#/components/schemas/PlanJson"}
    PlanJson:
      description: one element of "plans" in `chop plan --format json` (docs/json-format.md)
      type: object
      required: [number, part, cost, counts, steps, tree]
      additionalProperties: false
      properties:
        number: {type: integer, minimum: 1}
        part: {type: integer, minimum: 0}
        cost: {type: number}
        counts:
          type: object
          required: [actions, tasks, nodes]
          additionalProperties: false
          properties: {actions: {type: integer}, tasks: {type: integer}, nodes: {type: integer}}
        steps:
          type: array
          items:
            type: object
            required: [number, action, name, arguments, cost]
            additionalProperties: false
            properties:
              number: {type: integer, minimum: 1}
              action: {type: string}
              name: {type: string}
              arguments: {type: array, items: {type: string}}
              cost: {type: number}
        tree:
          type: object
          required: [roots, nodes]
          additionalProperties: false
          properties:
            roots: {type: array, items: {type: integer, minimum: 0}}
            nodes:
              type: array
              items:
                type: object
                required: [id, task, primitive, parent, children, steps]
                additionalProperties: false
                properties:
                  id: {type: integer, minimum: 0}
                  task: {type: string}
                  primitive: {type: boolean}
                  step: {type: integer, minimum: 1, nullable: true, description: "primitive: its step's number; null for a step the search dropped"}
                  method: {type: string}
                  method_index: {type: integer}
                  branch: {type: string, nullable: true}
                  branch_index: {type: integer}
                  parent: {type: integer, nullable: true}
                  children: {type: array, items: {type: integer, minimum: 0}}
                  steps: {type: array, items: {type: integer, minimum: 1}, description: the step numbers below this node}
    Schedule:
      type: object
      required: [policy, rows, requests, done, impossible, cancelled, unfinished, total_response, mean_response, max_response, makespan, categories, retired, deadlines, met, missed, total_lateness]
      additionalProperties: false
      properties:
        policy: {type: string, enum: [priority, arrival, jshop2]}
        retired: {type: integer, minimum: 0, description: finished requests left out of rows; every total below counts them}
        rows:
          description: the working set (as GET /requests)
          type: array
          items:
            type: object
            required: [request, task, category, rank, status, arrival, start, finish, response, projected, reason, actions, failures, preemptions, deadline, met, missed, lateness]
            additionalProperties: false
            properties:
              request: {type: integer}
              task: {type: string}
              category: {type: string}
              rank: {type: integer}
              status: {$ref: "#/components/schemas/Status"}
              arrival: {type: number}
              start: {$ref: "#/components/schemas/Time"}
              finish: {$ref: "#/components/schemas/Time"}
              response: {$ref: "#/components/schemas/Time"}
              projected: {type: boolean}
              reason: {type: string}
              actions: {type: integer}
              failures: {type: integer}
              preemptions: {type: integer}
              deadline: {$ref: "#/components/schemas/Time"}
              met: {type: boolean, description: done by its deadline}
              missed: {type: boolean, description: "done after its deadline, or open past it (forecast when projected)"}
              lateness: {$ref: "#/components/schemas/Time", description: finish minus deadline (negative when early); null without a deadline or a finish}
        requests: {type: integer}
        done: {type: integer}
        impossible: {type: integer}
        cancelled: {type: integer}
        unfinished: {type: integer}
        total_response: {type: number}
        mean_response: {type: number}
        max_response: {type: number}
        makespan: {type: number}
        deadlines: {type: integer, description: requests with a deadline}
        met: {type: integer}
        missed: {type: integer}
        total_lateness: {type: number, description: time past the deadlines missed}
        categories:
          type: array
          items:
            type: object
            required: [name, rank, done, total_response, missed, lateness]
            additionalProperties: false
            properties:
              name: {type: string}
              rank: {type: integer}
              done: {type: integer}
              total_response: {type: number}
              missed: {type: integer, description: deadlines missed}
              lateness: {type: number, description: time past the deadlines missed}
    TaskKinds:
      type: object
      required: [kinds]
      additionalProperties: false
      properties:
        kinds:
          type: array
          items:
            type: object
            required: [name, arity, category, rank, table_time]
            additionalProperties: false
            properties:
              name: {type: string}
              arity: {type: integer}
              category: {type: string}
              rank: {type: integer}
              table_time: {type: number}
    Event:
      type: object
      required: [seq, time, kind, request, text]
      properties:
        seq: {type: integer}
        time: {type: number}
        kind: {type: string, enum: [arrive, replan, preempt, start, finish, fail, change, done, impossible, cancel, note]}
        request: {type: integer}
        text: {type: string}
